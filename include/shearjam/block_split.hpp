#pragma once
// The neighbour list of a large system split by blocks of particles, for forces-only
// evaluations that give the same bits on any number of threads without a gather pass
// (forces_blocks.cpp; issue 12).
//
// A block is a fixed run of kBlockParticles / kParticleChunk consecutive tasks of the
// interleaved chunk order (chunk_at, parallel.hpp): about the same range of rows of the box
// for both species, since each is numbered along rows from kRowOrderMin particles on. The
// pairs of the list fall into
//  - each block's own pairs (both particles in it), in list order: summed by the serial fused
//    loop into the block's particles, on whichever thread runs the block;
//  - the pairs between blocks, in list order: summed by the same loop into compact per-slot
//    arrays, one slot per particle with such a pair (a "boundary" particle);
// and the force on a particle is its own block's sum plus, for a boundary particle, its slot's
// sum, in that order. The split depends only on the list and on the block size, never on the
// thread count, so neither does any bit. With one block it is the serial evaluation itself.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shearjam/neighbor_list.hpp"

namespace shearjam {

// Particles per block by default: 32 chunks; rows of the box about a quarter of its height at
// N = 32768. Large enough that few pairs cross between blocks (measured: docs/performance.md),
// small enough that two threads share the blocks of N = 16384 and up.
inline constexpr std::size_t kBlockParticles = 8192;

struct BlockSplit {
  std::size_t n = 0;               // particles
  std::size_t tasks_per_block = 0; // chunks of kParticleChunk particles per block
  std::size_t blocks = 0;
  std::uint64_t generation = 0;        // NeighborList::generation() of the list it was made from
  std::vector<std::int32_t> own_start; // block b's own pairs: [own_start[b], own_start[b+1])
  std::vector<std::int32_t> own_first, own_nbr; // the own pairs, block by block
  std::vector<std::int32_t> x_first, x_nbr;     // the pairs between blocks (particle indices)
  std::vector<std::int32_t> x_sfirst, x_snbr;   // ... and their particles' slots
  // block b's chunks c (particles [c kParticleChunk, ...)), increasing:
  // chunk_list[chunk_start[b] .. chunk_start[b+1])
  std::vector<std::int32_t> chunk_list, chunk_start;
  // boundary particles, block by block (increasing index within a block); slot = position
  std::vector<std::int32_t> boundary, boundary_start;
  // scratch of the split (kept to avoid allocation at rebuilds)
  std::vector<std::int32_t> block_of, slot_of;

  // Chunks [c kParticleChunk, ...) of block b, increasing, into `out` (cleared first).
  void chunks_of(std::size_t b, std::vector<std::size_t>& out) const;
};

// Blocks of n particles with block_particles per block (a multiple of kParticleChunk).
std::size_t block_count(std::size_t n, std::size_t block_particles);

// Splits the list (built for n particles) into blocks of block_particles; reuses s's storage.
void split_pairs(const NeighborList& nl, std::size_t n, std::size_t block_particles, BlockSplit& s);

} // namespace shearjam
