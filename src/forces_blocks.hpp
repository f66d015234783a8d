#pragma once
// The tasks of an evaluation by blocks (block_split.hpp), shared by the schedules that run them:
// one evaluation on any number of threads (forces_blocks.cpp), both evaluations of a Heun step
// in one sweep on one thread (forces_one_sweep.cpp) and in one parallel region on several
// (team_sweep, forces_blocks.cpp). Private to src/.
//
// A task writes only its own block's particles (forces, spine directions), its own slots and
// its own tally, and every sum has a fixed order, so the schedule changes no bit as long as
// each task runs after the tasks it reads: a group after its two blocks, a block's finish
// after its block and all of its groups.
#include <cstddef>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/parallel.hpp"
#include "shearjam/particles.hpp"

namespace shearjam::detail {

// fn(i0, i1) on each run of consecutive chunks of block t, particles [i0, i1): a block is two
// runs (one per half of the index range, chunk_at), so a pass over them streams.
template <class F> void for_block_runs(const BlockSplit& s, std::size_t t, std::size_t n, F&& fn) {
  for (std::int32_t q = s.chunk_start[t]; q < s.chunk_start[t + 1];) {
    std::int32_t r = q + 1;
    while (r < s.chunk_start[t + 1] && s.chunk_list[r] == s.chunk_list[r - 1] + 1) ++r;
    fn(static_cast<std::size_t>(s.chunk_list[q]) * kParticleChunk,
       std::min(n, static_cast<std::size_t>(s.chunk_list[r - 1] + 1) * kParticleChunk));
    q = r;
  }
}

// The fused loops of pair_scatter.hpp over pairs [k0, k1) of (I, J), which index both pk and
// the rows of sums (kSumRow: disks fx, fy; rods fx, fy, tau, unused), compiled once for every
// caller (the whole list in forces.cpp, a block or a group here).
void disk_range(std::size_t k0, std::size_t k1, const std::int32_t* I, const std::int32_t* J,
                const PackedDisk* pk, ImageBox b, double* sums, ForceTotals& tally);
void rod_range(std::size_t k0, std::size_t k1, const std::int32_t* I, const std::int32_t* J,
               const PackedParticle* pk, ImageBox b, double* sums, ForceTotals& tally);
// Rows [0, m) of sums (width w: 2 or 4) copied into the columns fx, fy and, for w = 4, tau,
// and set to zero: ForceField::pair_sums and block_sums hold zeros between evaluations (made
// so, and every row a kernel sums into is taken in the same evaluation), so no pass of its own
// clears them (at N = 262,144, 2% of a disk run was their memset).
void take_rows(double* sums, std::size_t m, std::size_t w, double* fx, double* fy, double* tau);

// The split brought up to date with the list (at rebuilds only), the slot and scratch arrays
// sized (they only grow: no allocation in the step loop), f.tally set to B + G zero tallies.
void prepare_blocks(const Particles& p, const NeighborList& nl, ForceField& f);

// Block t's positions packed into thread scratch w and its own pairs summed there (rows of
// sums, kSumRow), then copied to f.fx, f.fy, f.tau (with `out`: to out's rows in the block's
// local numbering, its spine directions too, and nothing to the arrays of N but the disks'
// torques); its slots' packed inputs filled and their sums zeroed. Blow-ups in tallies[t].
void run_block(std::size_t t, std::size_t w, const Particles& p, ImageBox b, ForceField& f,
               ForceTotals* tallies, const BlockRows* out = nullptr);

// Group g's pairs into their slots (both its blocks must have run). Blow-ups in
// tallies[blocks + g].
void run_group(std::size_t g, ImageBox b, ForceField& f, ForceTotals* tallies);

// Block q's forces made final (its slots added), then `then` over its runs of chunks. With
// `out` (where run_block summed them), the slots are added there and `then` reads them through
// f.rows (f.view set for each run).
void finish_block(std::size_t q, std::size_t n, ForceField& f, const ChunkPass* then,
                  const BlockRows* out = nullptr);

// The blow-ups of every task into tot: counted, and the first one in task order.
void collect_tallies(const std::vector<ForceTotals>& tallies, ForceTotals& tot);

// compute_forces_one_sweep on f.threads > 1 threads: both evaluations in one parallel region,
// each thread's second-stage blocks right behind its first-stage finishes, the correctors only
// once every block is predicted (forces_blocks.cpp). A stopped step has had no `second` (so no
// `undo`).
bool team_sweep(const Particles& p, const Box& box1, const Box& box2, const NeighborList& nl,
                ForceField& f, ForceTotals& tot1, ForceTotals& tot2, const OneSweepPasses& pass);

} // namespace shearjam::detail
