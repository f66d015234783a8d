#pragma once
// The forces-only fused loops over a range of listed pairs, written once: each block of pairs
// is computed by the pair law (pair_blocks.hpp) and then scattered, in pair order, to its two
// particles, the first particle's sum carried in registers while it stays the same (pairs are
// grouped by it). Used by the serial evaluation of the whole list (forces.cpp) and by the
// blocks of a large system (forces_blocks.cpp). Private to src/.
//
// I, J index both the packed inputs pk and the sums fx, fy (tau): the particles of the whole
// list (forces.cpp), the local numbering of one block and its block-sized scratch, or the
// slots of the pairs between blocks and their compact records and sums (forces_blocks.cpp,
// block_split.hpp). The sums must hold what to add to (zero at the start of an evaluation). A
// blow-up is reported in tot with the indices I, J of the pair; a caller whose indices are not
// particles maps them.
#include "pair_blocks.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace shearjam::detail {

__attribute__((always_inline)) inline void
disk_scatter_range(std::size_t np, const std::int32_t* __restrict first,
                   const std::int32_t* __restrict nbr, const PackedDisk* __restrict pk, ImageBox b,
                   double* fx, double* fy, ForceTotals& tot) {
  constexpr std::size_t B = kPairBlock;
  alignas(64) double bgx[B], bgy[B];
  for (std::size_t k0 = 0; k0 < np; k0 += B) {
    const std::size_t m = std::min(B, np - k0);
    const std::int32_t* __restrict I = first + k0, * __restrict J = nbr + k0;
    const std::int64_t coincident = disk_block(m, I, J, pk, b, bgx, bgy);
    // The first particle's sum is carried in registers while I[q] stays the same: the same
    // additions in the same order as fx[I[q]] += gx, without a store-to-load chain through
    // memory (6% of a step).
    std::int32_t cur = I[0];
    double sx = fx[cur], sy = fy[cur];
    for (std::size_t q = 0; q < m; ++q) {
      const double gx = bgx[q], gy = bgy[q];
      const std::int32_t i = I[q];
      if (i != cur) {
        fx[cur] = sx;
        fy[cur] = sy;
        cur = i;
        sx = fx[i];
        sy = fy[i];
      }
      sx += gx;
      sy += gy;
      fx[J[q]] -= gx;
      fy[J[q]] -= gy;
    }
    fx[cur] = sx;
    fy[cur] = sy;
    if (coincident > 0) [[unlikely]]
      locate_coincident(m, I, J, pk, b, tot);
  }
}

// Rods: a pair with nearly parallel spines (the side-side midpoint rule) or crossed spines is
// redone by the scalar kernel in the scatter pass, so every number equals pair_force's.
__attribute__((always_inline)) inline void
rod_scatter_range(std::size_t np, const std::int32_t* __restrict first,
                  const std::int32_t* __restrict nbr, const PackedParticle* __restrict pk,
                  ImageBox b, double* fx, double* fy, double* tau, ForceTotals& tot) {
  constexpr std::size_t B = kPairBlock;
  RodScratch s;
  alignas(64) double bfx[B], bfy[B], bti[B], btj[B];
  for (std::size_t k0 = 0; k0 < np; k0 += B) {
    const std::size_t m = std::min(B, np - k0);
    const std::int32_t* __restrict I = first + k0, * __restrict J = nbr + k0;
    rod_load(m, I, J, pk, s);
    rod_block(static_cast<int>(m), b, s.dx, s.dy, s.uxi, s.uyi, s.uxj, s.uyj, s.ai, s.aj, s.d, bfx,
              bfy, bti, btj, s.flag);
    std::int32_t cur = I[0];
    double sx = fx[cur], sy = fy[cur], st = tau[cur];
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t si = I[q], sj = J[q];
      if (si != cur) {
        fx[cur] = sx, fy[cur] = sy, tau[cur] = st;
        cur = si;
        sx = fx[si], sy = fy[si], st = tau[si];
      }
      double gx = bfx[q], gy = bfy[q], ti = bti[q], tj = btj[q];
      if (s.flag[q] == 2.0) [[unlikely]] {
        bool crossed = false;
        if (!rod_redo(s, q, pk[si].R, pk[sj].R, gx, gy, ti, tj, crossed)) {
          if (crossed && tot.crossed++ == 0) {
            tot.crossed_i = si;
            tot.crossed_j = sj;
          }
          continue;
        }
      }
      // no branch on flag == 0: a pair out of contact adds exact zeros
      sx += gx;
      sy += gy;
      st += ti;
      fx[sj] -= gx;
      fy[sj] -= gy;
      tau[sj] += tj;
    }
    fx[cur] = sx, fy[cur] = sy, tau[cur] = st;
  }
}

} // namespace shearjam::detail

#pragma GCC diagnostic pop
