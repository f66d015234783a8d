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
// The first stage runs the same way: a block's own pairs, a group once both its blocks have
// run, a block's finish once its groups have, the blocks taken in an order chosen per split
// (choose_order). The tasks are those of compute_forces_blocks and every sum keeps its order, so
// the forces, and the step, have the bits of the two evaluations run one after the other. The
// caller's `stop` ends the second stage early (the list must be rebuilt at the predicted state:
// Heun's count, known only when every block is predicted): the first stage then runs to its end and
// `undo` takes each block already corrected back to its predicted state, as if the second
// stage had not begun.
#include "forces_blocks.hpp"
#include "shearjam/forces.hpp"

#include <algorithm>
#include <stdexcept>

namespace shearjam {
using namespace detail;
namespace {

enum : unsigned char { kWaiting = 0, kRan = 1, kFinished = 2 };

// One evaluation's progress through the sweep: each block waiting, run or finished, and the
// number of its groups still to run.
struct Stage {
  ImageBox b;
  ForceTotals* tally;
  unsigned char* state;
  std::int32_t* pending;
};

struct Sweep {
  const Particles& p;
  ForceField& f;
  const OneSweepPasses& pass;
  Stage stage[2];
  bool crossed = false, stopped = false; // spines crossed in the first stage; second stopped

  // The in-flight slot r's rows (f.ring_*: block_particles each).
  BlockRows slot(std::int32_t r) const {
    const std::size_t o = static_cast<std::size_t>(r) * f.block_particles;
    if (f.disks) return {f.ring_fx.data() + o, f.ring_fy.data() + o, nullptr, nullptr, nullptr};
    return {f.ring_fx.data() + o, f.ring_fy.data() + o, f.ring_tau.data() + o,
            f.ring_ux.data() + o, f.ring_uy.data() + o};
  }

  // A slot for block q at stage k: the most recently freed one (still in cache), or a new one
  // (the arrays grow to the most blocks in flight, in the first sweep of a split: the schedule
  // is fixed by the split and the order, so steady stepping does not allocate).
  void take(int k, std::size_t q) {
    std::int32_t r;
    if (f.ring_free.empty()) {
      r = static_cast<std::int32_t>(f.ring_slots++);
      const std::size_t size = f.ring_slots * f.block_particles;
      for (Doubles* v : {&f.ring_fx, &f.ring_fy, &f.ring_tau, &f.ring_ux, &f.ring_uy})
        if (v->size() < size && (!f.disks || v == &f.ring_fx || v == &f.ring_fy)) v->resize(size);
    } else {
      r = f.ring_free.back();
      f.ring_free.pop_back();
    }
    f.ring_of[static_cast<std::size_t>(k) * f.split.blocks + q] = r;
  }
  std::int32_t slot_of(int k, std::size_t q) const {
    return f.ring_of[static_cast<std::size_t>(k) * f.split.blocks + q];
  }

  // Block q's forces of stage k are final: its pass, and after the first its second stage.
  void finish(int k, std::size_t q) {
    const ChunkPass* then = k == 0 ? &pass.first : &pass.second;
    if (f.ring) {
      const BlockRows out = slot(slot_of(k, q));
      finish_block(q, p.size(), f, then, &out);
      f.ring_free.push_back(slot_of(k, q));
    } else {
      finish_block(q, p.size(), f, then);
    }
    stage[k].state[q] = kFinished;
    if (k == 1) return;
    stopped = stopped || crossed || pass.stop->load(std::memory_order_relaxed);
    if (!stopped) run(1, q);
  }

  // Block q's own pairs at stage k, then each of its groups whose other block has run too, and
  // every block those complete.
  void run(int k, std::size_t q) {
    const BlockSplit& s = f.split;
    Stage& st = stage[k];
    if (f.ring) {
      take(k, q);
      const BlockRows out = slot(slot_of(k, q));
      run_block(q, 0, p, st.b, f, st.tally, &out);
    } else {
      run_block(q, 0, p, st.b, f, st.tally);
    }
    crossed = crossed || (k == 0 && st.tally[q].crossed > 0);
    st.state[q] = kRan;
    for (std::int32_t r = s.block_group_start[q]; r < s.block_group_start[q + 1]; ++r) {
      const auto g = static_cast<std::size_t>(s.block_group[static_cast<std::size_t>(r)]);
      const auto other = static_cast<std::size_t>(
          s.g_lo[g] == static_cast<std::int32_t>(q) ? s.g_hi[g] : s.g_lo[g]);
      if (st.state[other] == kWaiting) continue; // it runs this group when it runs
      run_group(g, st.b, f, st.tally);
      crossed = crossed || (k == 0 && st.tally[s.blocks + g].crossed > 0);
      --st.pending[q];
      if (--st.pending[other] == 0) finish(k, other);
    }
    if (st.pending[q] == 0) finish(k, q);
  }
};

// The sum over blocks of how many places later in `order` a block's first stage is final (its
// last partner's place minus its own): what the sweep keeps in flight.
std::size_t window(const BlockSplit& s, const std::vector<std::int32_t>& order,
                   std::vector<std::int32_t>& place) {
  place.resize(s.blocks);
  for (std::size_t i = 0; i < order.size(); ++i)
    place[static_cast<std::size_t>(order[i])] = static_cast<std::int32_t>(i);
  std::size_t sum = 0;
  for (std::size_t q = 0; q < s.blocks; ++q) {
    std::int32_t last = place[q];
    for (std::int32_t r = s.block_group_start[q]; r < s.block_group_start[q + 1]; ++r) {
      const auto g = static_cast<std::size_t>(s.block_group[static_cast<std::size_t>(r)]);
      last = std::max({last, place[static_cast<std::size_t>(s.g_lo[g])],
                       place[static_cast<std::size_t>(s.g_hi[g])]});
    }
    sum += static_cast<std::size_t>(last - place[q]);
  }
  return sum;
}

// The order of the blocks in the sweep, chosen at each new split (no bit depends on it): the
// blocks in turn, or the two halves interleaved with a shift t (0, B/2 + t, 1, B/2 + 1 + t,
// ...: with strips half the box high, reorder.hpp, a strip of the lower band beside one of the
// upper band; the Lees-Edwards pairs join the lower band's bottom to the upper band's top at
// an offset that moves with the strain, hence the shift), whichever keeps the fewest blocks in
// flight (window). Measured: rods at N = 262144 3% faster than the blocks in turn, disks the
// same (docs/performance.md, session 20).
void choose_order(ForceField& f) {
  const BlockSplit& s = f.split;
  const std::size_t B = s.blocks;
  if (f.sweep_order.size() == B && f.sweep_generation == s.generation) return;
  f.sweep_generation = s.generation;
  f.sweep_order.resize(B);
  for (std::size_t q = 0; q < B; ++q) f.sweep_order[q] = static_cast<std::int32_t>(q);
  if (B < 4 || B % 2 != 0) return;
  std::size_t best = window(s, f.sweep_order, f.sweep_place);
  std::vector<std::int32_t>& alt = f.sweep_alt;
  alt.resize(B);
  const std::size_t h = B / 2;
  std::size_t best_t = h;
  for (std::size_t t = 0; t < h; ++t) {
    for (std::size_t i = 0; i < h; ++i) {
      alt[2 * i] = static_cast<std::int32_t>(i);
      alt[2 * i + 1] = static_cast<std::int32_t>(h + (i + t) % h);
    }
    const std::size_t w = window(s, alt, f.sweep_place);
    if (w < best) best = w, best_t = t;
  }
  if (best_t < h)
    for (std::size_t i = 0; i < h; ++i) {
      f.sweep_order[2 * i] = static_cast<std::int32_t>(i);
      f.sweep_order[2 * i + 1] = static_cast<std::int32_t>(h + (i + best_t) % h);
    }
}

} // namespace

bool compute_forces_one_sweep(const Particles& p, const Box& box1, const Box& box2,
                              const NeighborList& nl, ForceField& f, ForceTotals& tot1,
                              ForceTotals& tot2, const OneSweepPasses& pass) {
  if (f.threads > 1) return team_sweep(p, box1, box2, nl, f, tot1, tot2, pass);
  tot1 = ForceTotals{};
  tot2 = ForceTotals{};
  prepare_blocks(p, nl, f);
  choose_order(f);
  const BlockSplit& s = f.split;
  const std::size_t n = p.size(), B = s.blocks;
  f.tally2.assign(f.tally.size(), ForceTotals{});
  f.sweep_state.assign(2 * B, kWaiting);
  f.sweep_pending.resize(2 * B);
  f.ring_of.resize(2 * B);
  // (slots of another size, or made for disks: made again)
  if (f.ring_block != f.block_particles ||
      (!f.disks && f.ring_tau.size() < f.ring_slots * f.block_particles))
    f.ring_slots = 0, f.ring_block = f.block_particles;
  // every slot free, the lowest on top (a new split may need more: Sweep::take)
  f.ring_free.clear();
  for (std::size_t r = f.ring_slots; r-- > 0;) f.ring_free.push_back(static_cast<std::int32_t>(r));
  for (std::size_t q = 0; q < B; ++q)
    f.sweep_pending[q] = f.sweep_pending[B + q] =
        s.block_group_start[q + 1] - s.block_group_start[q];
  Sweep sw{p,
           f,
           pass,
           {{box1.image(), f.tally.data(), f.sweep_state.data(), f.sweep_pending.data()},
            {box2.image(), f.tally2.data(), f.sweep_state.data() + B, f.sweep_pending.data() + B}}};
  for (const std::int32_t q : f.sweep_order) sw.run(0, static_cast<std::size_t>(q));
  collect_tallies(f.tally, tot1);
  if (sw.stopped) {
    for (std::size_t q = 0; q < B; ++q)
      if (sw.stage[1].state[q] == kFinished) for_block_runs(s, q, n, pass.undo);
    return false;
  }
  for (std::size_t q = 0; q < B; ++q)
    if (sw.stage[1].state[q] != kFinished)
      throw std::logic_error("compute_forces_one_sweep: a block was never finished");
  collect_tallies(f.tally2, tot2);
  return true;
}

} // namespace shearjam
