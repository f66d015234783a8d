// Forces-only evaluation of a large system by blocks of particles (block_split.hpp), on any
// number of threads with the same bits. Thread t takes a band of consecutive blocks and runs
// them in order; after each block it sums the groups of pairs between blocks that block
// completes (when the group's other block is its own), and then finishes every block whose
// forces are final: the slot sums added, and the caller's per-particle pass if it gave one
// (compute_forces_then), while the block's data is still in this core's cache. On one thread
// that is the whole evaluation, a wavefront over the bands of the box. On several, the few
// groups across two threads' bands (and the blocks in them) follow after one barrier.
// No floating-point sum is shared between tasks and every sum has a fixed order, so which
// thread runs which task changes no bit.
#include <algorithm>
#include <omp.h>

#include "forces_blocks.hpp"
#include "pair_scatter.hpp"
#include "shearjam/block_split.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/multiversion.hpp"
#include "shearjam/parallel.hpp"
#include "shearjam/trig.hpp"

namespace shearjam {
using namespace detail;
namespace {

// Spine directions of particles [i0, i0 + m) into ux[0 .. m), uy[0 .. m) (the arrays of N
// from i0, or a block's in-flight scratch) and their packed inputs into pk[0 .. m).
SHEARJAM_MULTIVERSION void prepare_rods(std::size_t i0, std::size_t m, const Particles& p,
                                        const ForceField& f, double* ux, double* uy,
                                        PackedParticle* pk) {
  sin_cos_array(p.theta.data() + i0, uy, ux, m);
  detail::pack_rods(i0, i0 + m, p.x.data(), p.y.data(), ux, uy, spine_column(p, f.species),
                    radius_column(p, f.species), pk);
}

SHEARJAM_MULTIVERSION void prepare_disks(std::size_t i0, std::size_t m, const Particles& p,
                                         const ForceField& f, PackedDisk* pk) {
  detail::pack_disks(i0, i0 + m, p.x.data(), p.y.data(), radius_column(p, f.species), pk);
}

// A blow-up's pair reported by a kernel in its own indices, mapped to particles.
template <class Map> void report_particles(ForceTotals& tally, Map&& particle) {
  if (tally.crossed == 0) return;
  tally.crossed_i = particle(tally.crossed_i);
  tally.crossed_j = particle(tally.crossed_j);
}

// The blocks of thread t of T: [first_block(t), first_block(t + 1)), consecutive, so that a
// thread's blocks are one band of the box and most groups have both blocks on one thread.
std::size_t first_block(std::size_t t, std::size_t T, std::size_t B) { return t * B / T; }
std::size_t owner(std::size_t q, std::size_t T, std::size_t B) { return ((q + 1) * T - 1) / B; }

// Whether group g's two blocks are on different threads (then it waits for the barrier).
bool across_threads(const BlockSplit& s, std::size_t g, std::size_t T) {
  return owner(static_cast<std::size_t>(s.g_lo[g]), T, s.blocks) !=
         owner(static_cast<std::size_t>(s.g_hi[g]), T, s.blocks);
}

// Whether every group of block q has both blocks on q's thread.
bool inner(const BlockSplit& s, std::size_t q, std::size_t T) {
  if (s.max_partner[q] < 0) return true;
  const std::size_t t = owner(q, T, s.blocks);
  return owner(static_cast<std::size_t>(s.min_partner[q]), T, s.blocks) == t &&
         owner(static_cast<std::size_t>(s.max_partner[q]), T, s.blocks) == t;
}

// One thread's share: its blocks in order, each followed by the groups it completes whose
// other block is this thread's too, and (with `finish`) by the blocks whose forces are then
// final (their data still in cache). Blocks with a group across threads wait for the second
// phase; without `finish` every block waits (team_sweep's second stage).
void run_share(std::size_t t, std::size_t T, const Particles& p, ImageBox b, ForceField& f,
               ForceTotals* tally, const ChunkPass* then, bool finish = true) {
  const BlockSplit& s = f.split;
  const std::size_t B = s.blocks;
  for (std::size_t k = first_block(t, T, B); k < first_block(t + 1, T, B); ++k) {
    run_block(k, t, p, b, f, tally);
    for (auto g = static_cast<std::size_t>(s.hi_start[k]);
         g < static_cast<std::size_t>(s.hi_start[k + 1]); ++g)
      if (!across_threads(s, g, T)) run_group(g, b, f, tally); // hi = k is this thread's
    if (!finish) continue;
    for (std::int32_t r = s.fin_start[k]; r < s.fin_start[k + 1]; ++r) {
      const auto q = static_cast<std::size_t>(s.fin_block[r]);
      if (inner(s, q, T)) finish_block(q, p.size(), f, then);
    }
  }
}

// Whether any group's two blocks are on different threads: the same answer on every thread.
bool any_across(const BlockSplit& s, std::size_t T) {
  for (std::size_t g = 0; g < s.groups(); ++g)
    if (across_threads(s, g, T)) return true;
  return false;
}

// This thread's part of a team of T inside a parallel region. A team smaller than asked for
// (e.g. inside another parallel region): thread 0 runs every thread's part in turn, so the
// work and its order stay those of T threads.
struct TeamPart {
  std::size_t T, team, me;
  explicit TeamPart(std::size_t threads)
      : T(threads), team(static_cast<std::size_t>(omp_get_num_threads())),
        me(static_cast<std::size_t>(omp_get_thread_num())) {}
  template <class F> void each(F&& fn) const {
    if (team == T)
      fn(me);
    else if (me == 0)
      for (std::size_t t = 0; t < T; ++t) fn(t);
  }
};

// Every thread of the team: the groups across threads (no two share a slot, so any thread, any
// order), then a barrier (the end of the loop).
void run_cross_groups(std::size_t T, ImageBox b, ForceField& f, ForceTotals* tally) {
  const BlockSplit& s = f.split;
  const std::size_t G = s.groups();
#pragma omp for schedule(dynamic, 1)
  for (std::size_t g = 0; g < G; ++g)
    if (across_threads(s, g, T)) run_group(g, b, f, tally);
}

// Thread t's blocks finished in order: those that waited for the groups across threads, or
// (all) every one.
void finish_band(std::size_t t, std::size_t T, std::size_t n, ForceField& f, const ChunkPass* then,
                 bool all) {
  const BlockSplit& s = f.split;
  for (std::size_t q = first_block(t, T, s.blocks); q < first_block(t + 1, T, s.blocks); ++q)
    if (all || !inner(s, q, T)) finish_block(q, n, f, then);
}

// T > 1 threads: each its share, then (if any group is across threads) those groups after one
// barrier and the blocks that waited for them, each on the thread that ran it.
void run_team(std::size_t T, const Particles& p, ImageBox b, ForceField& f, const ChunkPass* then) {
  const bool across = any_across(f.split, T);
#pragma omp parallel num_threads(static_cast<int>(T))
  {
    const TeamPart part(T);
    part.each([&](std::size_t t) { run_share(t, T, p, b, f, f.tally.data(), then); });
    if (across) {
#pragma omp barrier
      run_cross_groups(T, b, f, f.tally.data());
      part.each([&](std::size_t t) { finish_band(t, T, p.size(), f, then, false); });
    }
  }
}

bool any_crossed(const std::vector<ForceTotals>& tallies) {
  return std::any_of(tallies.begin(), tallies.end(),
                     [](const ForceTotals& t) { return t.crossed > 0; });
}

} // namespace

namespace detail {

// The sums of pairs [k0, k1) of (I, J), which index both pk and the sums' rows (disks: fx, fy;
// rods: fx, fy, tau, unused).
SHEARJAM_MULTIVERSION void disk_range(std::size_t k0, std::size_t k1, const std::int32_t* I,
                                      const std::int32_t* J, const PackedDisk* pk, ImageBox b,
                                      double* sums, ForceTotals& tally) {
  detail::disk_scatter_range(k1 - k0, I + k0, J + k0, pk, b, reinterpret_cast<V2*>(sums), tally);
}

SHEARJAM_MULTIVERSION void rod_range(std::size_t k0, std::size_t k1, const std::int32_t* I,
                                     const std::int32_t* J, const PackedParticle* pk, ImageBox b,
                                     double* sums, ForceTotals& tally) {
  detail::rod_scatter_range(k1 - k0, I + k0, J + k0, pk, b, reinterpret_cast<V4d*>(sums), tally);
}

SHEARJAM_MULTIVERSION void take_rows(double* __restrict sums, std::size_t m, std::size_t w,
                                     double* __restrict fx, double* __restrict fy,
                                     double* __restrict tau) {
  if (w == 2) {
    for (std::size_t l = 0; l < m; ++l) {
      fx[l] = sums[2 * l], fy[l] = sums[2 * l + 1];
      sums[2 * l] = 0.0, sums[2 * l + 1] = 0.0;
    }
    return;
  }
  for (std::size_t l = 0; l < m; ++l) {
    fx[l] = sums[4 * l], fy[l] = sums[4 * l + 1], tau[l] = sums[4 * l + 2];
    sums[4 * l] = 0.0, sums[4 * l + 1] = 0.0, sums[4 * l + 2] = 0.0;
  }
}

// Block t on scratch w (the running thread's): its packed inputs, per run of consecutive
// chunks, and its own pairs summed into the zero sums, all in the block's local numbering in
// block-sized scratch that stays in this core's L2; the sums copied to the block's particles
// (the same additions from +0 in the same order as into the particle arrays: the same bits),
// the slots' packed inputs copied from the scratch, and the slot sums zeroed for the groups to
// come. (Packed into arrays of N instead, as up to 0.3.6, the records were written back to
// memory and read again by the pairs between blocks half a sweep later: 64 B per disk and
// 128 B per rod per evaluation at large N; docs/performance.md, session 19.)
void run_block(std::size_t t, std::size_t w, const Particles& p, ImageBox b, ForceField& f,
               ForceTotals* tallies, const BlockRows* out) {
  const BlockSplit& s = f.split;
  const std::size_t n = p.size(), o = w * f.block_particles, W = sum_width(f);
  ForceTotals& tally = tallies[t];
  const bool torques = !torques_stay_zero(f);
  PackedDisk* dk = f.disks ? f.block_disk_pack.data() + o : nullptr;
  PackedParticle* rk = f.disks ? nullptr : f.block_pack.data() + o;
  double* ls = f.block_sums.data() + kSumRow * o; // (rows of kSumRow, W of them used)
  std::size_t m = 0; // the block's particles
  for_block_runs(s, t, n, [&](std::size_t i0, std::size_t i1) {
    if (f.disks)
      prepare_disks(i0, i1 - i0, p, f, dk + m);
    else if (out)
      prepare_rods(i0, i1 - i0, p, f, out->ux + m, out->uy + m, rk + m);
    else
      prepare_rods(i0, i1 - i0, p, f, f.ux.data() + i0, f.uy.data() + i0, rk + m);
    m += i1 - i0;
  });
  // (ls holds zeros: every row summed into is taken, copied and zeroed, below)
  const auto k0 = static_cast<std::size_t>(s.own_start[t]),
             k1 = static_cast<std::size_t>(s.own_start[t + 1]);
  if (f.disks)
    disk_range(k0, k1, s.own_first.data(), s.own_nbr.data(), dk, b, ls, tally);
  else
    rod_range(k0, k1, s.own_first.data(), s.own_nbr.data(), rk, b, ls, tally);
  report_particles(tally, [&](std::int32_t l) { return s.particle_of(t, l); });
  // the sums to the arrays of N, or to the slot `out` (the disks' torques stay in the arrays
  // of N either way)
  if (out) take_rows(ls, m, W, out->fx, out->fy, out->tau);
  std::size_t l = 0;
  if (!out || (f.disks && torques))
    for_block_runs(s, t, n, [&](std::size_t i0, std::size_t i1) {
      if (!out)
        take_rows(ls + W * l, i1 - i0, W, f.fx.data() + i0, f.fy.data() + i0, f.tau.data() + i0);
      if (f.disks && torques)
        std::fill(f.tau.begin() + static_cast<std::ptrdiff_t>(i0),
                  f.tau.begin() + static_cast<std::ptrdiff_t>(i1), 0.0);
      l += i1 - i0;
    });
  const auto q0 = static_cast<std::size_t>(s.slot_start[t]),
             q1 = static_cast<std::size_t>(s.slot_start[t + 1]);
  const std::int32_t* loc = s.slot_local.data();
  if (f.disks)
    for (std::size_t q = q0; q < q1; ++q) f.slot_disk_pack[q] = dk[loc[q]];
  else
    for (std::size_t q = q0; q < q1; ++q) f.slot_pack[q] = rk[loc[q]];
  std::fill(f.slot_sums.begin() + static_cast<std::ptrdiff_t>(W * q0),
            f.slot_sums.begin() + static_cast<std::ptrdiff_t>(W * q1), 0.0);
}

// Group g's pairs into their slots, from the slots' packed inputs (both blocks must have run).
void run_group(std::size_t g, ImageBox b, ForceField& f, ForceTotals* tallies) {
  const BlockSplit& s = f.split;
  const auto k0 = static_cast<std::size_t>(s.g_start[g]),
             k1 = static_cast<std::size_t>(s.g_start[g + 1]);
  ForceTotals& tally = tallies[s.blocks + g];
  if (f.disks)
    disk_range(k0, k1, s.x_sfirst.data(), s.x_snbr.data(), f.slot_disk_pack.data(), b,
               f.slot_sums.data(), tally);
  else
    rod_range(k0, k1, s.x_sfirst.data(), s.x_snbr.data(), f.slot_pack.data(), b,
              f.slot_sums.data(), tally);
  report_particles(tally,
                   [&](std::int32_t q) { return s.slot_particle[static_cast<std::size_t>(q)]; });
}

// Block q's forces made final (own sum + its slots, other block increasing), then the
// caller's pass over its runs of chunks, so that the pass streams (chunk by chunk, alternating
// between the halves, it was 6% slower on one thread: disks, N = 16384).
void finish_block(std::size_t q, std::size_t n, ForceField& f, const ChunkPass* then,
                  const BlockRows* out) {
  const BlockSplit& s = f.split;
  // slot k's row added at index i of fx, fy, tau (disks: a slot holds no torque, and the
  // particle's stays +0)
  const std::size_t W = sum_width(f);
  const auto add_slot = [&](std::int32_t k, std::size_t i, double* fx, double* fy, double* tau) {
    const double* c = f.slot_sums.data() + W * static_cast<std::size_t>(k);
    fx[i] += c[0];
    fy[i] += c[1];
    if (W == 4) tau[i] += c[2];
  };
  if (!out) {
    for (std::int32_t k = s.slot_start[q]; k < s.slot_start[q + 1]; ++k)
      add_slot(k, static_cast<std::size_t>(s.slot_particle[k]), f.fx.data(), f.fy.data(),
               f.tau.data());
    if (then) for_block_runs(s, q, n, *then);
    return;
  }
  // the same additions into the slot, at the particle's local index
  for (std::int32_t k = s.slot_start[q]; k < s.slot_start[q + 1]; ++k)
    add_slot(k, static_cast<std::size_t>(s.slot_local[k]), out->fx, out->fy, out->tau);
  if (!then) return;
  struct Off { // (the arrays of N again after the pass, also if it throws)
    ForceField::View& v;
    ~Off() { v.on = false; }
  } off{f.view};
  std::size_t l = 0;
  for_block_runs(s, q, n, [&](std::size_t i0, std::size_t i1) {
    const ForceRows r =
        f.disks ? ForceRows{out->fx + l, out->fy + l, f.tau.data() + i0, f.ux.data() + i0,
                            f.uy.data() + i0}
                : ForceRows{out->fx + l, out->fy + l, out->tau + l, out->ux + l, out->uy + l};
    f.view = {true, i0, i1, r};
    (*then)(i0, i1);
    l += i1 - i0;
  });
}

void prepare_blocks(const Particles& p, const NeighborList& nl, ForceField& f) {
  const std::size_t n = p.size();
  f.disks = field_disks(f, p);
  if (f.split.generation != nl.generation() || f.split.n != n ||
      f.split.tasks_per_block * kParticleChunk != f.block_particles)
    split_pairs(nl, n, f.block_particles, f.split); // at list rebuilds only
  const BlockSplit& s = f.split;
  const std::size_t nslot = s.slot_particle.size(), B = s.blocks, G = s.groups();
  // resize, not assign: no allocation once the arrays have reached their largest size
  if (f.slot_sums.size() < kSumRow * nslot) f.slot_sums.resize(kSumRow * nslot);
  f.tally.assign(B + G, ForceTotals{});
  const auto T = static_cast<std::size_t>(std::max(1, f.threads));
  // the scratch: once per run, not per step (resize only grows)
  const std::size_t scratch = T * f.block_particles;
  if (f.disks) {
    if (f.block_disk_pack.size() < scratch) f.block_disk_pack.resize(scratch);
    if (f.slot_disk_pack.size() < nslot) f.slot_disk_pack.resize(nslot);
  } else {
    if (f.block_pack.size() < scratch) f.block_pack.resize(scratch);
    if (f.slot_pack.size() < nslot) f.slot_pack.resize(nslot);
  }
  if (f.block_sums.size() < kSumRow * scratch) f.block_sums.resize(kSumRow * scratch);
}

void collect_tallies(const std::vector<ForceTotals>& tallies, ForceTotals& tot) {
  // blow-ups: counted over every task; the first one in task order (blocks, then groups)
  for (const ForceTotals& t : tallies) {
    if (t.crossed > 0 && tot.crossed == 0) {
      tot.crossed_i = t.crossed_i;
      tot.crossed_j = t.crossed_j;
    }
    tot.crossed += t.crossed;
  }
}

// Both evaluations of a Heun step on T > 1 threads in one parallel region (forces_blocks.hpp).
// The first stage is run_team's. Then each thread runs its blocks' second-stage forces and the
// groups between them at once, since they read only its own blocks' predicted positions, but
// finishes none yet. After a barrier every block is predicted, so `stop` and the first stage's
// blow-ups are known, the same on every thread. Only then do the groups across the threads and
// the correctors run, so a stopped step has no block to take back. The tasks and their sums are
// run_team's, twice: the bits of two evaluations.
bool team_sweep(const Particles& p, const Box& box1, const Box& box2, const NeighborList& nl,
                ForceField& f, ForceTotals& tot1, ForceTotals& tot2, const OneSweepPasses& pass) {
  tot1 = ForceTotals{};
  tot2 = ForceTotals{};
  prepare_blocks(p, nl, f);
  const auto T = static_cast<std::size_t>(f.threads);
  const std::size_t n = p.size();
  const bool across = any_across(f.split, T);
  f.tally2.assign(f.tally.size(), ForceTotals{});
  const ImageBox b1 = box1.image(), b2 = box2.image();
  bool go = false;
#pragma omp parallel num_threads(static_cast<int>(T))
  {
    const TeamPart part(T);
    part.each([&](std::size_t t) { run_share(t, T, p, b1, f, f.tally.data(), &pass.first); });
    if (across) {
#pragma omp barrier
      run_cross_groups(T, b1, f, f.tally.data());
      part.each([&](std::size_t t) { finish_band(t, T, n, f, &pass.first, false); });
    }
    part.each(
        [&](std::size_t t) { run_share(t, T, p, b2, f, f.tally2.data(), nullptr, false); });
#pragma omp barrier
    const bool on = !pass.stop->load(std::memory_order_relaxed) && !any_crossed(f.tally);
    if (on) {
      if (across) run_cross_groups(T, b2, f, f.tally2.data());
      part.each([&](std::size_t t) { finish_band(t, T, n, f, &pass.second, true); });
    }
    if (part.me == 0) go = on;
  }
  collect_tallies(f.tally, tot1);
  if (!go) return false;
  collect_tallies(f.tally2, tot2);
  return true;
}

} // namespace detail

bool uses_blocks(const ForceField& f, std::size_t n) {
  return n >= f.parallel_min && block_count(n, f.block_particles) > 1;
}

void compute_forces_blocks(const Particles& p, const Box& box, const NeighborList& nl,
                           ForceField& f, ForceTotals& tot, const ChunkPass* then) {
  tot = ForceTotals{};
  prepare_blocks(p, nl, f);
  const ImageBox b = box.image();
  const auto T = static_cast<std::size_t>(std::max(1, f.threads));
  // one thread: the share alone, without a parallel region, whose join libgomp ends with a
  // system call (3-6% of a step at N = 16384 here: docs/performance.md, session 15)
  if (T == 1)
    run_share(0, 1, p, b, f, f.tally.data(), then);
  else
    run_team(T, p, b, f, then);
  collect_tallies(f.tally, tot);
}

} // namespace shearjam
