#pragma once
// Memory order of large systems: particles renumbered along a Hilbert curve through the box,
// so that neighbours in space sit near each other in the particle arrays (issue 12, target 3:
// a flat cost per particle as N grows). Shear scrambles any order over strains of a few, so
// System renumbers every kReorderEvery-th neighbour-list rebuild (simulation.hpp).
//
// Invisible in every output: a renumbering permutes only positions, angles and the tags
// (Particles::tag) within one species, whose particles share every per-particle constant; the
// GSD writer puts each particle back at its tag. It changes the order of the force sums, so the
// bits of a run depend on it: it is on only from kReorderMin particles (like the row order of
// random starts), and it is a function of the trajectory alone (same for any thread count,
// restored exactly by checkpoints, which store the tags).
#include <cstdint>

#include "shearjam/particles.hpp"

namespace shearjam {

inline constexpr std::int64_t kReorderMin = 8192; // particles
inline constexpr std::uint64_t kReorderEvery = 4; // neighbour-list rebuilds

// Position of cell (cx, cy) along the Hilbert curve through the 2^bits x 2^bits cells
// (0 <= cx, cy < 2^bits, bits <= 31): consecutive positions are edge-neighbouring cells.
std::uint64_t hilbert_index(unsigned bits, std::uint32_t cx, std::uint32_t cy);

// Renumbers the particles of each species (runs of equal R and a) in the order of their cells
// (side >= cell, in [0, L)^2; centres outside are clamped to the edge cells) along the Hilbert
// curve, ties in the current order. Permutes x, y, theta and tag (set to the identity first
// if empty). Deterministic; O(N log N).
void order_along_curve(Particles& p, double cell, double L);

} // namespace shearjam
