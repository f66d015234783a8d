#pragma once
// The neighbour list of a large system split by blocks of particles, for forces-only
// evaluations that give the same bits on any number of threads without a gather pass
// (forces_blocks.cpp; issue 12).
//
// A block is a fixed run of kBlockParticles / kParticleChunk consecutive tasks of the
// interleaved chunk order (chunk_at, parallel.hpp): about the same piece of the box for both
// species, since each is numbered by tiles of half a block from kRowOrderMin particles on
// (order_by_blocks, reorder.hpp: strips half the box high above N = 24576, bands across the
// box below), so a block mostly has pairs with the few blocks around it. The pairs of the list
// fall into
//  - each block's own pairs (both particles in it), in list order, as indices of the block's
//    local numbering (its chunks in increasing order, kParticleChunk local indices each):
//    summed by the serial fused loop into block-sized scratch that stays in the core's L2
//    (packed inputs and sums), then copied to the block's particles;
//  - the pairs between blocks, grouped by their two blocks (lo < hi; groups ordered by hi,
//    then lo), in list order within a group: summed by the same loop into compact per-slot
//    arrays, one slot per particle and other block it has pairs with (a "boundary" particle
//    has one slot per such block), with packed inputs per slot copied from the block's scratch
//    when the block runs, so that no array of N packed records is needed;
// and the force on a particle is its own block's sum plus its slots' sums, in increasing
// order of the other block. Each sum has one order, fixed by the list and the block size
// alone, and no two groups share a slot, so the groups may run in any order on any thread:
// no bit depends on the thread count. With one block it is the serial evaluation itself.
//
// A block's forces are final once its own pairs and every group it is in are summed: at the
// latest when block last(q) = max(q, hi of its groups) has run, which is what lets one thread
// finish each block (add its slots, run the caller's pass) while its data is still in cache.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shearjam/neighbor_list.hpp"
#include "shearjam/parallel.hpp"

namespace shearjam {

// Particles per block by default: 32 chunks; at N = 32768 a quarter of the box (a strip half
// its height and half its width, reorder.hpp). Large enough that few pairs cross between
// blocks (measured: docs/performance.md), small enough that two threads share the blocks of
// N = 16384 and up.
inline constexpr std::size_t kBlockParticles = 8192;

struct BlockSplit {
  std::size_t n = 0;               // particles
  std::size_t tasks_per_block = 0; // chunks of kParticleChunk particles per block
  std::size_t blocks = 0;
  std::uint64_t generation = 0;        // NeighborList::generation() of the list it was made from
  std::vector<std::int32_t> own_start; // block b's own pairs: [own_start[b], own_start[b+1])
  // the own pairs, block by block, in each block's local numbering (particle_of)
  std::vector<std::int32_t> own_first, own_nbr;
  // the pairs between blocks, group by group: their particles (x_first, x_nbr; what the slots
  // are built from) and their particles' slots (x_sfirst, x_snbr; all the kernels read, with
  // the slots' packed records)
  std::vector<std::int32_t> x_first, x_nbr, x_sfirst, x_snbr;
  // group g: blocks g_lo[g] < g_hi[g], pairs [g_start[g], g_start[g+1]) of the x_ arrays;
  // the groups of hi = k are [hi_start[k], hi_start[k+1])
  std::vector<std::int32_t> g_lo, g_hi, g_start, hi_start;
  // block b's chunks c (particles [c kParticleChunk, ...)), increasing:
  // chunk_list[chunk_start[b] .. chunk_start[b+1])
  std::vector<std::int32_t> chunk_list, chunk_start;
  // slots, block by block, particle by particle (increasing index), other block increasing:
  // slot q is particle slot_particle[q]'s sum of its pairs with one other block; block b's
  // slots are [slot_start[b], slot_start[b+1])
  std::vector<std::int32_t> slot_particle, slot_start;
  std::vector<std::int32_t> slot_local; // slot q's particle in its block's local numbering
  // block b's lowest and highest other block in a group (-1: none), and the blocks whose
  // forces are final after block k has run (last(q) = k): fin_block[fin_start[k] ..)
  std::vector<std::int32_t> min_partner, max_partner, fin_start, fin_block;
  // the groups block b is in (as lo or hi), increasing: block_group[block_group_start[b] ..)
  std::vector<std::int32_t> block_group_start, block_group;
  // scratch of the split (kept to avoid allocation at rebuilds)
  std::vector<std::int32_t> block_of, slot_of, local_of;
  std::vector<std::int64_t> sort_keys;

  // Chunks [c kParticleChunk, ...) of block b, increasing, into `out` (cleared first).
  void chunks_of(std::size_t b, std::vector<std::size_t>& out) const;
  std::size_t groups() const { return g_lo.size(); }
  // The particle of local index l of block b.
  std::int32_t particle_of(std::size_t b, std::int32_t l) const {
    const auto c =
        static_cast<std::size_t>(chunk_list[static_cast<std::size_t>(chunk_start[b]) +
                                            static_cast<std::size_t>(l) / kParticleChunk]);
    return static_cast<std::int32_t>(c * kParticleChunk +
                                     static_cast<std::size_t>(l) % kParticleChunk);
  }
};

// Blocks of n particles with block_particles per block (a multiple of kParticleChunk).
std::size_t block_count(std::size_t n, std::size_t block_particles);

// Splits the list (built for n particles) into blocks of block_particles; reuses s's storage.
void split_pairs(const NeighborList& nl, std::size_t n, std::size_t block_particles, BlockSplit& s);

} // namespace shearjam
