#pragma once
// The forces-only fused loops over a range of listed pairs, written once: each block of pairs
// is computed by the pair law (pair_blocks.hpp) and then scattered, in pair order, to its two
// particles, the first particle's sum carried in registers while it stays the same (pairs are
// grouped by it). Used by the serial evaluation of the whole list (forces.cpp) and by the
// blocks of a large system (forces_blocks.cpp). Private to src/.
//
// I, J index both the packed inputs pk and the rows of the sums: the particles of the whole
// list (forces.cpp), the local numbering of one block and its block-sized scratch, or the
// slots of the pairs between blocks and their compact records and sums (forces_blocks.cpp,
// block_split.hpp). A row is one particle's sums side by side, (fx, fy) for disks and (fx, fy,
// tau, unused) for rods (kSumRow, forces.hpp), so that a pair's second particle takes one
// read-modify-write of 16 or 32 bytes instead of two or three of 8: 3% of a disk step and 4% of
// a rod step at N = 1024 (docs/performance.md, session 25). The additions are those of separate
// arrays, lane by lane in the same order, so the bits are too. The sums must hold what to add
// to (zero at the start of an evaluation). A blow-up is reported in tot with the indices I, J
// of the pair; a caller whose indices are not particles maps them.
#include "pair_blocks.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace shearjam::detail {

// One particle's sums: (fx, fy) for disks, (fx, fy, tau, unused) for rods.
typedef double V2 __attribute__((vector_size(16)));
typedef double V4d __attribute__((vector_size(32)));

__attribute__((always_inline)) inline void
disk_scatter_range(std::size_t np, const std::int32_t* __restrict first,
                   const std::int32_t* __restrict nbr, const PackedDisk* __restrict pk, ImageBox b,
                   V2* fxy, ForceTotals& tot) {
  constexpr std::size_t B = kPairBlock;
  alignas(64) double bgx[B], bgy[B];
  for (std::size_t k0 = 0; k0 < np; k0 += B) {
    const std::size_t m = std::min(B, np - k0);
    const std::int32_t* __restrict I = first + k0, * __restrict J = nbr + k0;
    const std::int64_t coincident = disk_block(m, I, J, pk, b, bgx, bgy);
    // The first particle's sum in registers: without it a store-to-load chain through memory
    // (6% of a step). (Inlined into a larger function, GCC 12 kept it on the stack, 5% of a disk
    // step: so every caller goes through detail::disk_range, compiled once.)
    std::int32_t cur = I[0];
    V2 s = fxy[cur];
    for (std::size_t q = 0; q < m; ++q) {
      const V2 g = {bgx[q], bgy[q]};
      const std::int32_t i = I[q];
      if (i != cur) {
        fxy[cur] = s;
        cur = i;
        s = fxy[i];
      }
      s += g;
      fxy[J[q]] -= g;
    }
    fxy[cur] = s;
    if (coincident > 0) [[unlikely]]
      locate_coincident(m, I, J, pk, b, tot);
  }
}

// Rods: a pair with nearly parallel spines (the side-side midpoint rule) or crossed spines is
// redone by the scalar kernel in the scatter pass, so every number equals pair_force's. The
// second particle's force is subtracted as the addition of its negative (IEEE 754 defines
// x - y as x + (-y)): the same bits as fx[j] -= gx.
__attribute__((always_inline)) inline void
rod_scatter_range(std::size_t np, const std::int32_t* __restrict first,
                  const std::int32_t* __restrict nbr, const PackedParticle* __restrict pk,
                  ImageBox b, V4d* fxyt, ForceTotals& tot) {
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
    V4d acc = fxyt[cur];
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t si = I[q], sj = J[q];
      if (si != cur) {
        fxyt[cur] = acc;
        cur = si;
        acc = fxyt[si];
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
      acc += V4d{gx, gy, ti, 0.0};
      fxyt[sj] += V4d{-gx, -gy, tj, 0.0};
    }
    fxyt[cur] = acc;
  }
}

} // namespace shearjam::detail

#pragma GCC diagnostic pop
