// Forces-only evaluation on several threads, bit-identical to the serial fused loops of
// forces.cpp for every thread count. Two passes over fixed chunks:
//  1. every listed pair k computes its force (and torques) into per-pair arrays, with the same
//     block code as the serial loops (pair_blocks.hpp), so pair k has the same bits;
//  2. every chunk of particles sums its pairs in increasing k, exactly the order in which the
//     serial loop scatters them to each particle: first the pairs whose second particle is in
//     the chunk (the transposed list, all of lower index than a particle's own), subtracting,
//     then the chunk's own pairs, adding.
// Neither pass shares a floating-point sum between chunks, so the split cannot change a bit.
#include <algorithm>

#include "pair_blocks.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/multiversion.hpp"
#include "shearjam/parallel.hpp"
#include "shearjam/trig.hpp"

namespace shearjam {
namespace {

constexpr std::size_t kParticleTask = NeighborList::kChunk; // particles per task
static_assert(kParticleTask == kParticleChunk, "the force passes and the per-particle loops "
                                               "must cut the particles alike (same thread)");

struct PairInputs {
  const std::int32_t *first, *nbr;
  const double *x, *y, *R, *a, *ux, *uy;
  const PackedParticle* pk;
  const PackedDisk* dpk;
  ImageBox b;
};

// Spine directions and packed inputs of particles [i0, i0 + m) (rods).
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

// Pass 1 writes each pair's results side by side (disks: force on i; rods: force on i and the
// two torques), so that the gather touches one cache line per pair, not one per quantity.
SHEARJAM_MULTIVERSION void disk_pairs(std::size_t k0, std::size_t k1, const PairInputs& in,
                                      double* out, ForceTotals& tally) {
  alignas(64) double bgx[detail::kPairBlock], bgy[detail::kPairBlock];
  for (std::size_t k = k0; k < k1; k += detail::kPairBlock) {
    const std::size_t m = std::min(detail::kPairBlock, k1 - k);
    const std::int32_t *I = in.first + k, *J = in.nbr + k;
    if (detail::disk_block(m, I, J, in.dpk, in.b, bgx, bgy) > 0)
        [[unlikely]]
      detail::locate_coincident(m, I, J, in.x, in.y, in.b, tally);
    double* o = out + 2 * k;
    for (std::size_t q = 0; q < m; ++q) o[2 * q] = bgx[q], o[2 * q + 1] = bgy[q];
  }
}

SHEARJAM_MULTIVERSION void rod_pairs(std::size_t k0, std::size_t k1, const PairInputs& in,
                                     double* out, ForceTotals& tally) {
  detail::RodScratch s;
  constexpr std::size_t B = detail::kPairBlock;
  alignas(64) double bfx[B], bfy[B], bti[B], btj[B];
  for (std::size_t k = k0; k < k1; k += B) {
    const std::size_t m = std::min(B, k1 - k);
    const std::int32_t *I = in.first + k, *J = in.nbr + k;
    detail::rod_load(m, I, J, in.pk, s);
    detail::rod_block(static_cast<int>(m), in.b, s.dx, s.dy, s.uxi, s.uyi, s.uxj,
                      s.uyj, s.ai, s.aj, s.d, bfx, bfy, bti, btj, s.flag);
    for (std::size_t q = 0; q < m; ++q) {
      if (s.flag[q] != 2.0) [[likely]]
        continue;
      double fx = 0.0, fy = 0.0, t1 = 0.0, t2 = 0.0;
      bool crossed = false;
      // a pair that adds nothing in the serial loop adds exact zeros here: the same sums
      detail::rod_redo(s, q, in.R[I[q]], in.R[J[q]], fx, fy, t1, t2, crossed);
      bfx[q] = fx, bfy[q] = fy, bti[q] = t1, btj[q] = t2;
      if (crossed && tally.crossed++ == 0) {
        tally.crossed_i = I[q];
        tally.crossed_j = J[q];
      }
    }
    double* o = out + 4 * k;
    for (std::size_t q = 0; q < m; ++q)
      o[4 * q] = bfx[q], o[4 * q + 1] = bfy[q], o[4 * q + 2] = bti[q], o[4 * q + 3] = btj[q];
  }
}

// Pass 2 for chunk c of particles [i0, i1): first every pair whose second particle is in the
// chunk, in increasing pair index (subtracting), then the chunk's own pairs, in order (adding).
// Each particle thus receives its contributions in the serial loop's order: all the pairs in
// which it is second have a lower index than its own. A flat loop over pairs, not over
// particles, so there is no inner loop of varying length. Starting from +0 and adding +-0 never
// gives -0, so skipping a zero (the serial loop's `continue`) and adding it are the same.
// S: doubles per pair in `out` (2: disks, 4: rods).
template <std::size_t S>
__attribute__((always_inline)) inline void
gather(std::size_t c, std::size_t i0, std::size_t i1, const NeighborList& nl,
       const double* __restrict out, double* __restrict fx, double* __restrict fy,
       double* __restrict tau) {
  const std::int32_t *start = nl.start().data(), *first = nl.first().data(), *nbr = nl.nbr().data(),
                     *in_start = nl.in_start().data(), *in_pair = nl.in_pair().data();
  for (std::size_t i = i0; i < i1; ++i) fx[i] = 0.0, fy[i] = 0.0, tau[i] = 0.0;
  for (std::int32_t q = in_start[c]; q < in_start[c + 1]; ++q) {
    const std::int32_t k = in_pair[q], j = nbr[k];
    const double* o = out + S * static_cast<std::size_t>(k);
    fx[j] -= o[0];
    fy[j] -= o[1];
    if constexpr (S == 4) tau[j] += o[3];
  }
  for (std::int32_t k = start[i0]; k < start[i1]; ++k) {
    const std::int32_t i = first[k];
    const double* o = out + S * static_cast<std::size_t>(k);
    fx[i] += o[0];
    fy[i] += o[1];
    if constexpr (S == 4) tau[i] += o[2];
  }
}

SHEARJAM_MULTIVERSION void gather_disks(std::size_t c, std::size_t i0, std::size_t i1,
                                        const NeighborList& nl, ForceField& f) {
  gather<2>(c, i0, i1, nl, f.pair_out.data(), f.fx.data(), f.fy.data(), f.tau.data());
}

SHEARJAM_MULTIVERSION void gather_rods(std::size_t c, std::size_t i0, std::size_t i1,
                                       const NeighborList& nl, ForceField& f) {
  gather<4>(c, i0, i1, nl, f.pair_out.data(), f.fx.data(), f.fy.data(), f.tau.data());
}

} // namespace
void compute_forces_threaded(const Particles& p, const Box& box, const NeighborList& nl,
                             ForceField& f, ForceTotals& tot) {
  tot = ForceTotals{};
  const std::size_t n = p.size(), np = nl.pairs();
  f.disks = all_disks(p);
  // resize, not assign: no allocation once the arrays have reached the list's length
  f.pair_out.resize((f.disks ? 2 : 4) * np);
  const std::size_t particle_tasks = (n + kParticleTask - 1) / kParticleTask;
  f.tally.assign(particle_tasks, ForceTotals{});
  const std::int32_t* start = nl.start().data();
  if (!f.disks && f.pack.size() != n) f.pack.resize(n); // once per run, not per step
  if (f.disks && f.disk_pack.size() != n) f.disk_pack.resize(n);
  const PairInputs in{nl.first().data(), nl.nbr().data(), p.x.data(),  p.y.data(),
                      p.R.data(),        p.a.data(),      f.ux.data(), f.uy.data(),
                      f.pack.data(),     f.disk_pack.data(), box.image()};
  const bool disks = f.disks;
#pragma omp parallel num_threads(f.threads)
  {
#pragma omp for schedule(static)
    for (std::size_t q = 0; q < particle_tasks; ++q) {
      const std::size_t i0 = chunk_at(q, particle_tasks) * kParticleTask,
                        m = std::min(kParticleTask, n - i0);
      disks ? prepare_disks(i0, m, p, f) : prepare_rods(i0, m, p, f);
    }
#pragma omp for schedule(static)
    for (std::size_t q = 0; q < particle_tasks; ++q) {
      // the pairs of chunk c's particles (CSR): chunk c of the gather below runs on the same
      // thread (same static schedule), so the gather reads mostly its own results
      const std::size_t c = chunk_at(q, particle_tasks);
      const std::size_t i0 = c * kParticleTask, i1 = std::min(n, i0 + kParticleTask);
      const auto k0 = static_cast<std::size_t>(start[i0]), k1 = static_cast<std::size_t>(start[i1]);
      if (disks)
        disk_pairs(k0, k1, in, f.pair_out.data(), f.tally[c]);
      else
        rod_pairs(k0, k1, in, f.pair_out.data(), f.tally[c]);
    }
#pragma omp for schedule(static)
    for (std::size_t q = 0; q < particle_tasks; ++q) {
      const std::size_t c = chunk_at(q, particle_tasks);
      const std::size_t i0 = c * kParticleTask, i1 = std::min(n, i0 + kParticleTask);
      disks ? gather_disks(c, i0, i1, nl, f) : gather_rods(c, i0, i1, nl, f);
    }
  }
  for (const ForceTotals& t : f.tally) { // the first crossing in pair order, as serially
    if (t.crossed > 0 && tot.crossed == 0) {
      tot.crossed_i = t.crossed_i;
      tot.crossed_j = t.crossed_j;
    }
    tot.crossed += t.crossed;
  }
}

} // namespace shearjam
