// Forces-only evaluation of a large system by blocks of particles (block_split.hpp), on any
// number of threads with the same bits. Three phases, each split into fixed tasks:
//  1. every block: its particles' spine directions and packed inputs, then its own pairs into
//     their sums (from zero) with the serial fused loop (pair_scatter.hpp), so each block is
//     the one-thread kernel on its share of the list;
//  2. the pairs between blocks into the compact slot sums, by the same loop;
//  3. block by block, each boundary particle's slot sum added to its own;
// then, in the same parallel region, the caller's per-particle pass if it gave one
// (compute_forces_then).
// No floating-point sum is shared between tasks and every sum has a fixed order, so which
// thread runs which task changes no bit.
#include <algorithm>

#include "pair_scatter.hpp"
#include "shearjam/block_split.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/multiversion.hpp"
#include "shearjam/parallel.hpp"
#include "shearjam/trig.hpp"

namespace shearjam {
namespace {

// Spine directions and packed inputs of particles [i0, i0 + m).
SHEARJAM_MULTIVERSION void prepare_rods(std::size_t i0, std::size_t m, const Particles& p,
                                        ForceField& f) {
  sin_cos_array(p.theta.data() + i0, f.uy.data() + i0, f.ux.data() + i0, m);
  detail::pack_rods(i0, i0 + m, p.x.data(), p.y.data(), f.ux.data(), f.uy.data(), p.a.data(),
                    p.R.data(), f.pack.data());
}

SHEARJAM_MULTIVERSION void prepare_disks(std::size_t i0, std::size_t m, const Particles& p,
                                         ForceField& f) {
  detail::pack_disks(i0, i0 + m, p.x.data(), p.y.data(), p.R.data(), f.disk_pack.data());
}

// The sums of pairs [k0, k1) of (I, J) into out (slots SI, SJ when Slots).
template <bool Slots>
SHEARJAM_MULTIVERSION void
disk_range(std::size_t k0, std::size_t k1, const std::int32_t* I, const std::int32_t* J,
           const std::int32_t* SI, const std::int32_t* SJ, const Particles& p, const ForceField& f,
           ImageBox b, double* ox, double* oy, ForceTotals& tally) {
  detail::disk_scatter_range<Slots>(k1 - k0, I + k0, J + k0, Slots ? SI + k0 : nullptr,
                                    Slots ? SJ + k0 : nullptr, f.disk_pack.data(), p.x.data(),
                                    p.y.data(), b, ox, oy, tally);
}

template <bool Slots>
SHEARJAM_MULTIVERSION void
rod_range(std::size_t k0, std::size_t k1, const std::int32_t* I, const std::int32_t* J,
          const std::int32_t* SI, const std::int32_t* SJ, const Particles& p, const ForceField& f,
          ImageBox b, double* ox, double* oy, double* ot, ForceTotals& tally) {
  detail::rod_scatter_range<Slots>(k1 - k0, I + k0, J + k0, Slots ? SI + k0 : nullptr,
                                   Slots ? SJ + k0 : nullptr, f.pack.data(), p.R.data(), b, ox, oy,
                                   ot, tally);
}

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

// Task t: t < blocks is block t (phase 1), t = blocks the pairs between blocks (phase 2).
void run_task(std::size_t t, const Particles& p, ImageBox b, ForceField& f) {
  const BlockSplit& s = f.split;
  const std::size_t n = p.size();
  ForceTotals& tally = f.tally[t];
  if (t == s.blocks) {
    const std::size_t nx = s.x_first.size(), nbnd = s.boundary.size();
    std::fill_n(f.cfx.begin(), nbnd, 0.0);
    std::fill_n(f.cfy.begin(), nbnd, 0.0);
    std::fill_n(f.ctau.begin(), nbnd, 0.0);
    if (f.disks)
      disk_range<true>(0, nx, s.x_first.data(), s.x_nbr.data(), s.x_sfirst.data(), s.x_snbr.data(),
                       p, f, b, f.cfx.data(), f.cfy.data(), tally);
    else
      rod_range<true>(0, nx, s.x_first.data(), s.x_nbr.data(), s.x_sfirst.data(), s.x_snbr.data(),
                      p, f, b, f.cfx.data(), f.cfy.data(), f.ctau.data(), tally);
    return;
  }
  // the block's packed inputs and zeroed sums, per run of consecutive chunks, just before its
  // pairs read them: in this core's L2, not fetched back from L3 or memory as after one packing
  // pass over every particle (N = 262144: 8-16 MB of records)
  for_block_runs(s, t, n, [&](std::size_t i0, std::size_t i1) {
    f.disks ? prepare_disks(i0, i1 - i0, p, f) : prepare_rods(i0, i1 - i0, p, f);
    std::fill(f.fx.begin() + i0, f.fx.begin() + i1, 0.0);
    std::fill(f.fy.begin() + i0, f.fy.begin() + i1, 0.0);
    std::fill(f.tau.begin() + i0, f.tau.begin() + i1, 0.0);
  });
  const auto k0 = static_cast<std::size_t>(s.own_start[t]),
             k1 = static_cast<std::size_t>(s.own_start[t + 1]);
  if (f.disks)
    disk_range<false>(k0, k1, s.own_first.data(), s.own_nbr.data(), nullptr, nullptr, p, f, b,
                      f.fx.data(), f.fy.data(), tally);
  else
    rod_range<false>(k0, k1, s.own_first.data(), s.own_nbr.data(), nullptr, nullptr, p, f, b,
                     f.fx.data(), f.fy.data(), f.tau.data(), tally);
}

// Phase 3 for block b: own sum + slot sum, for each of its boundary particles.
void add_slots(std::size_t b, ForceField& f) {
  const BlockSplit& s = f.split;
  for (std::int32_t q = s.boundary_start[b]; q < s.boundary_start[b + 1]; ++q) {
    const auto i = static_cast<std::size_t>(s.boundary[q]);
    f.fx[i] += f.cfx[q];
    f.fy[i] += f.cfy[q];
    f.tau[i] += f.ctau[q];
  }
}

bool no_crossing(const std::vector<ForceTotals>& tally) {
  for (const ForceTotals& t : tally)
    if (t.crossed > 0) return false;
  return true;
}

} // namespace

bool uses_blocks(const ForceField& f, std::size_t n) {
  return n >= f.parallel_min && block_count(n, f.block_particles) > 1;
}

void compute_forces_blocks(const Particles& p, const Box& box, const NeighborList& nl,
                           ForceField& f, ForceTotals& tot, const ChunkPass* then) {
  tot = ForceTotals{};
  const std::size_t n = p.size();
  f.disks = all_disks(p);
  if (f.split.generation != nl.generation() || f.split.n != n ||
      f.split.tasks_per_block * kParticleChunk != f.block_particles)
    split_pairs(nl, n, f.block_particles, f.split); // at list rebuilds only
  const BlockSplit& s = f.split;
  const std::size_t nbnd = s.boundary.size(), tasks = s.blocks + 1;
  // resize, not assign: no allocation once the arrays have reached their largest size
  if (f.cfx.size() < nbnd)
    for (auto* v : {&f.cfx, &f.cfy, &f.ctau}) v->resize(nbnd);
  f.tally.assign(tasks, ForceTotals{});
  if (!f.disks && f.pack.size() != n) f.pack.resize(n); // once per run, not per step
  if (f.disks && f.disk_pack.size() != n) f.disk_pack.resize(n);
  const ImageBox b = box.image();
#pragma omp parallel num_threads(f.threads)
  {
    // the blocks (packing, zeroing, own pairs), then the pairs between blocks, which read
    // every block's packed records, on one thread, then the slot sums
#pragma omp for schedule(static)
    for (std::size_t t = 0; t < s.blocks; ++t) run_task(t, p, b, f);
#pragma omp single
    run_task(s.blocks, p, b, f);
    // With a pass, no barrier after the slot sums: block q's sums and its particles' pass run
    // on the same thread, as OpenMP assigns the iterations of two static loops of the same
    // count in one region to the same threads (OpenMP 5.2, 11.5.3).
    if (then) {
#pragma omp for schedule(static) nowait
      for (std::size_t q = 0; q < s.blocks; ++q) add_slots(q, f);
    } else {
#pragma omp for schedule(static)
      for (std::size_t q = 0; q < s.blocks; ++q) add_slots(q, f);
    }
    // the caller's per-particle pass, once the block's forces are final and only if no spines
    // crossed (the tallies are final after the single's barrier, every thread sees the same
    // ones and takes the same branch): block by block in the blocks' schedule, so each core
    // reads the forces it wrote, over each block's runs of chunks, so the pass streams (chunk
    // by chunk, alternating between the halves, it was 6% slower on one thread: disks,
    // N = 16384)
    if (then && no_crossing(f.tally)) {
#pragma omp for schedule(static) nowait // the region's end waits
      for (std::size_t t = 0; t < s.blocks; ++t) for_block_runs(s, t, n, *then);
    }
  }
  // blow-ups: counted over every task; the first one in task order (blocks, then between)
  for (const ForceTotals& t : f.tally) {
    if (t.crossed > 0 && tot.crossed == 0) {
      tot.crossed_i = t.crossed_i;
      tot.crossed_j = t.crossed_j;
    }
    tot.crossed += t.crossed;
  }
}

} // namespace shearjam
