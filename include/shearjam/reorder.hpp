#pragma once
// Memory order of large systems (issue 12, target 3: a flat cost per particle as N grows):
// particles numbered along rows of the box (order_by_rows, init.hpp: rows of the list range in
// height, x within a row), so that a particle's neighbours sit near it in the arrays and the
// pair loop reads them in a few advancing streams. Shear keeps rows but scrambles the order
// within them over strains of order one, so System renumbers every kReorderEvery-th
// neighbour-list rebuild (simulation.hpp). Rows beat a Hilbert curve through cells of the same
// size on this machine (rods, N = 262144: 95 against 118 ns per particle-step, one thread;
// scrambled order 160; docs/performance.md).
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

// Renumbers p along rows of height row_height (order_by_rows), its tags with it (set to the
// identity first if empty). Deterministic; O(N log N).
void renumber(Particles& p, double row_height);

} // namespace shearjam
