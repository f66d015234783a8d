#pragma once
// Memory order of large systems (issue 12, target 3: a flat cost per particle as N grows):
// particles numbered so that a particle's neighbours sit near it in the arrays and inside its
// own block of the force evaluation (block_split.hpp), and a block is a compact piece of the
// box. Each species (a run of equal shape) is cut into tiles of half a block (kBlockParticles
// / 2 particles: a block is the same tile of both species): the species sorted by y into bands
// of C tiles, a band by x into its tiles, and a tile numbered along rows of the list range in
// height (x within a row). C = block_columns(tiles): two bands of strips when the tile count
// is even, so blocks are strips half the box high (against rows across the whole box, one
// thread: disks 13-21% faster at N = 65536 and 262144, rods 8-17% at 65536 and 0-10% at
// 262144; tiles nearer square gained less, docs/performance.md, session 17); fewer than four
// tiles (N <= 24576) or a prime count give C = 1, the rows order of 0.2.6-0.3.4
// (order_by_rows, init.hpp). Rows beat a Hilbert curve through cells of
// the same size on this machine (rods, N = 262144: 95 against 118 ns per particle-step).
// Shear keeps rows but scrambles the order within them over strains of order one, so System
// renumbers every kReorderEvery-th neighbour-list rebuild (simulation.hpp).
//
// Invisible in every output: a renumbering permutes only positions, angles and the tags
// (Particles::tag) within one species, whose particles share every per-particle constant; the
// GSD writer puts each particle back at its tag. It changes the order of the force sums, so the
// bits of a run depend on it: it is on only from kReorderMin particles (like the order of
// random starts), and it is a function of the trajectory alone (same for any thread count,
// restored exactly by checkpoints, which store the tags).
#include <cstddef>
#include <cstdint>

#include "shearjam/particles.hpp"

namespace shearjam {

inline constexpr std::int64_t kReorderMin = 8192; // particles
inline constexpr std::uint64_t kReorderEvery = 4; // neighbour-list rebuilds

// The columns C of a species' `tiles` tiles: the largest divisor of tiles not above tiles / 2
// (1 below 4 tiles, and for a prime count).
std::size_t block_columns(std::size_t tiles);

// Renumbers each species of p by tiles of `tile` particles as above (rows of height row_height
// within a tile), permuting positions, angles and the tags if there are any. Deterministic;
// O(N log N).
void order_by_blocks(Particles& p, double row_height, std::size_t tile);

// order_by_blocks with tiles of kBlockParticles / 2, the tags with it (set to the identity
// first if empty).
void renumber(Particles& p, double row_height);

} // namespace shearjam
