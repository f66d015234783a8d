// Both forces-only evaluations of a Heun step in one sweep over the blocks, on one thread
// (issue 12, target 3). Evaluated one after the other, as by compute_forces_then, each stage
// streams the whole system through memory at large N: a block's data is read by the first
// stage and again by the second a sweep later, long out of cache. Here a block's second-stage
// tasks run as soon as what they read is ready, while its data is still in cache:
//  - its second-stage forces (run_block at the predicted positions) right after its first
//    stage is finished (forces final, then the caller's predictor: pass `first`);
//  - a group's second-stage pairs as soon as both its blocks have run their second stage;
//  - its second finish (the caller's corrector: pass `second`) once its block and all its
//    groups have.
// The tasks are those of compute_forces_blocks and every sum keeps its order, so the forces,
// and the step, have the bits of the two evaluations run one after the other. The caller's
// `stop` ends the second stage early (the list must be rebuilt at the predicted state: Heun's
// count, known only when every block is predicted): the first stage then runs to its end and
// `undo` takes each block already corrected back to its predicted state, as if the second
// stage had not begun.
#include "forces_blocks.hpp"
#include "shearjam/forces.hpp"

#include <stdexcept>

namespace shearjam {
using namespace detail;
namespace {

enum : unsigned char { kWaiting = 0, kRan = 1, kFinished = 2 };

struct Sweep {
  const Particles& p;
  ImageBox b1, b2;
  ForceField& f;
  const OneSweepPasses& pass;

  void finish_second(std::size_t q) {
    finish_block(q, p.size(), f, &pass.second);
    f.sweep_state[q] = kFinished;
  }

  // Block q's second stage (its first is finished): its own pairs, then each of its groups
  // whose other block has run too, and every block those complete.
  void start_second(std::size_t q) {
    const BlockSplit& s = f.split;
    run_block(q, 0, p, b2, f, f.tally2.data());
    f.sweep_state[q] = kRan;
    for (std::int32_t k = s.block_group_start[q]; k < s.block_group_start[q + 1]; ++k) {
      const auto g = static_cast<std::size_t>(s.block_group[static_cast<std::size_t>(k)]);
      const auto other = static_cast<std::size_t>(
          s.g_lo[g] == static_cast<std::int32_t>(q) ? s.g_hi[g] : s.g_lo[g]);
      if (f.sweep_state[other] == kWaiting) continue; // it runs this group when it starts
      run_group(g, b2, f, f.tally2.data());
      --f.sweep_pending[q];
      if (--f.sweep_pending[other] == 0) finish_second(other);
    }
    if (f.sweep_pending[q] == 0) finish_second(q);
  }
};

} // namespace

bool compute_forces_one_sweep(const Particles& p, const Box& box1, const Box& box2,
                              const NeighborList& nl, ForceField& f, ForceTotals& tot1,
                              ForceTotals& tot2, const OneSweepPasses& pass) {
  if (f.threads != 1) throw std::logic_error("compute_forces_one_sweep: one thread only");
  tot1 = ForceTotals{};
  tot2 = ForceTotals{};
  prepare_blocks(p, nl, f);
  const BlockSplit& s = f.split;
  const std::size_t n = p.size(), B = s.blocks;
  f.tally2.assign(f.tally.size(), ForceTotals{});
  f.sweep_state.assign(B, kWaiting);
  f.sweep_pending.resize(B);
  for (std::size_t q = 0; q < B; ++q)
    f.sweep_pending[q] = s.block_group_start[q + 1] - s.block_group_start[q];
  Sweep sw{p, box1.image(), box2.image(), f, pass};
  bool stopped = false;
  for (std::size_t k = 0; k < B; ++k) {
    // the first stage as compute_forces_blocks runs it on one thread
    run_block(k, 0, p, sw.b1, f, f.tally.data());
    bool crossed = f.tally[k].crossed > 0;
    for (auto g = static_cast<std::size_t>(s.hi_start[k]);
         g < static_cast<std::size_t>(s.hi_start[k + 1]); ++g) {
      run_group(g, sw.b1, f, f.tally.data());
      crossed = crossed || f.tally[B + g].crossed > 0;
    }
    // (spines crossed: the state is lost, the caller reports the first stage's blow-up)
    stopped = stopped || crossed;
    for (std::int32_t r = s.fin_start[k]; r < s.fin_start[k + 1]; ++r) {
      const auto q = static_cast<std::size_t>(s.fin_block[static_cast<std::size_t>(r)]);
      finish_block(q, n, f, &pass.first);
      stopped = stopped || *pass.stop;
      if (!stopped) sw.start_second(q);
    }
  }
  collect_tallies(f.tally, tot1);
  if (stopped) {
    for (std::size_t q = 0; q < B; ++q)
      if (f.sweep_state[q] == kFinished) for_block_runs(s, q, n, pass.undo);
    return false;
  }
  for (std::size_t q = 0; q < B; ++q)
    if (f.sweep_state[q] != kFinished)
      throw std::logic_error("compute_forces_one_sweep: a block was never finished");
  collect_tallies(f.tally2, tot2);
  return true;
}

} // namespace shearjam
