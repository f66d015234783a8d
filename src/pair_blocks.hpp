#pragma once
// The pair law of the forces-only kernels, written once for a block of listed pairs and used by
// the serial fused loops (forces.cpp) and the threaded two-pass loops (forces_threaded.cpp), so
// both compute every pair with the same expressions and hence the same bits. Private to src/.
// Everything is always_inline so that each multiversioned clone gets its own vector code.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "shearjam/box.hpp"
#include "shearjam/contact.hpp"
#include "shearjam/forces.hpp"

namespace shearjam::detail {

// Pairs per block: the block's scratch stays in L1 and the loop over it vectorises.
inline constexpr std::size_t kPairBlock = 64;

// Disks: force on i of each pair q < m of the block (I[q], J[q]) into gx, gy (k_e / 2R_s);
// returns how many pairs have coincident centres (a blow-up, located by the caller). One
// dependency-free loop: minimum image, overlap 1 - r/d_ij and |F|/r = overlap / (d_ij r) with
// one division; branch-free since about half the listed pairs touch.
__attribute__((always_inline)) inline std::int64_t
disk_block(std::size_t m, const std::int32_t* __restrict I, const std::int32_t* __restrict J,
           const double* __restrict x, const double* __restrict y, const double* __restrict R,
           ImageBox b, double* __restrict gx, double* __restrict gy) {
  std::int64_t coincident = 0;
  for (std::size_t q = 0; q < m; ++q) {
    const std::int32_t i = I[q], j = J[q];
    double dx = x[i] - x[j], dy = y[i] - y[j];
    Box::minimum_image(dx, dy, b);
    const double r2 = dx * dx + dy * dy;
    const double c = harmonic_contact(r2, std::max(std::sqrt(r2), 1e-300), R[i] + R[j]).c;
    gx[q] = c * dx;
    gy[q] = c * dy;
    coincident += r2 == 0.0;
  }
  return coincident;
}

// The first coincident pair of a block in pair order, counted into tot (a blow-up: no normal).
inline void locate_coincident(std::size_t m, const std::int32_t* I, const std::int32_t* J,
                              const double* x, const double* y, ImageBox b,
                              ForceTotals& tot) {
  for (std::size_t q = 0; q < m; ++q) {
    double dx = x[I[q]] - x[J[q]], dy = y[I[q]] - y[J[q]];
    Box::minimum_image(dx, dy, b);
    if (dx * dx + dy * dy == 0.0 && tot.crossed++ == 0) {
      tot.crossed_i = I[q];
      tot.crossed_j = J[q];
    }
  }
}

// Rods: the per-pair inputs of a block, gathered into contiguous scratch.
struct RodScratch {
  alignas(64) double dx[kPairBlock], dy[kPairBlock], uxi[kPairBlock], uyi[kPairBlock],
      uxj[kPairBlock], uyj[kPairBlock], ai[kPairBlock], aj[kPairBlock], d[kPairBlock];
  alignas(64) double flag[kPairBlock]; // 0: no contact, 1: contact, 2: redo with pair_force
};

__attribute__((always_inline)) inline void
rod_load(std::size_t m, const std::int32_t* __restrict I, const std::int32_t* __restrict J,
         const double* __restrict x, const double* __restrict y, const double* __restrict ux,
         const double* __restrict uy, const double* __restrict a, const double* __restrict R,
         RodScratch& s) {
  for (std::size_t q = 0; q < m; ++q) {
    const std::int32_t i = I[q], j = J[q];
    s.dx[q] = x[i] - x[j];
    s.dy[q] = y[i] - y[j];
    s.uxi[q] = ux[i];
    s.uyi[q] = uy[i];
    s.uxj[q] = ux[j];
    s.uyj[q] = uy[j];
    s.ai[q] = a[i];
    s.aj[q] = a[j];
    s.d[q] = R[i] + R[j];
  }
}

// The vectorisable part of a rod block: spine distance and force of each loaded pair.
__attribute__((always_inline)) inline void
rod_block(int m, ImageBox im, double* __restrict bdx, double* __restrict bdy,
          const double* __restrict buxi, const double* __restrict buyi,
          const double* __restrict buxj, const double* __restrict buyj,
          const double* __restrict bai, const double* __restrict baj, const double* __restrict bd,
          double* __restrict bfx, double* __restrict bfy, double* __restrict bti,
          double* __restrict btj, double* __restrict bflag) {
  for (int q = 0; q < m; ++q) {
    double dx = bdx[q], dy = bdy[q];
    Box::minimum_image(dx, dy, im);
    bdx[q] = dx;
    bdy[q] = dy;
    // spine_distance() written out with selects only (no branch, so the loop vectorises);
    // the expressions are the same, so are the results.
    const double uix = buxi[q], uiy = buyi[q], ujx = buxj[q], ujy = buyj[q];
    const double ai = bai[q], aj = baj[q];
    const double di = dx * uix + dy * uiy, dj = dx * ujx + dy * ujy, cc = uix * ujx + uiy * ujy;
    const double xj = ujx * dy - ujy * dx, xi = uix * dy - uiy * dx, sn = ujx * uiy - ujy * uix;
    const double tp = dj + ai * cc, tm = dj - ai * cc, pp = xj + ai * sn, pm = xj - ai * sn;
    const double tpc = std::min(std::max(tp, -aj), aj), tmc = std::min(std::max(tm, -aj), aj);
    const double rp = pp * pp + (tp - tpc) * (tp - tpc), rm = pm * pm + (tm - tmc) * (tm - tmc);
    const double sp = aj * cc - di, sm = -aj * cc - di, qp = -aj * sn - xi, qm = aj * sn - xi;
    const double spc = std::min(std::max(sp, -ai), ai), smc = std::min(std::max(sm, -ai), ai);
    const double rq = qp * qp + (sp - spc) * (sp - spc), rn = qm * qm + (sm - smc) * (sm - smc);
    double r2 = rm, gs = -ai, gt = tmc;
    bool b = rp < r2;
    r2 = b ? rp : r2, gs = b ? ai : gs, gt = b ? tpc : gt;
    b = rn < r2;
    r2 = b ? rn : r2, gs = b ? smc : gs, gt = b ? -aj : gt;
    b = rq < r2;
    r2 = b ? rq : r2, gs = b ? spc : gs, gt = b ? aj : gt;
    const double dij = bd[q];
    // 0/1 masks as doubles (comparisons feeding selects), so the whole body vectorises
    const double crossed =
        ((pp * pm < 0.0 ? 1.0 : 0.0) * (qp * qm < 0.0 ? 1.0 : 0.0)) + (r2 == 0.0 ? 1.0 : 0.0);
    const double touch = r2 < dij * dij ? 1.0 : 0.0;
    const double special = crossed + (std::abs(sn) <= kParallelTolerance ? 1.0 : 0.0);
    const double c = touch * harmonic_contact(r2, std::sqrt(std::max(r2, 1e-300)), dij).c;
    const double gx = c * (dx + gs * uix - gt * ujx);
    const double gy = c * (dy + gs * uiy - gt * ujy);
    bfx[q] = gx;
    bfy[q] = gy;
    bti[q] = gs * (uix * gy - uiy * gx);
    btj[q] = -gt * (ujx * gy - ujy * gx);
    bflag[q] = (touch + crossed > 0.0) ? (special > 0.0 ? 2.0 : 1.0) : 0.0;
  }
}

// A pair flagged 2 by rod_block (nearly parallel or crossed spines) redone by the scalar
// pair_force. Returns false when the pair adds nothing (no contact, or crossed: *crossed set).
__attribute__((always_inline)) inline bool rod_redo(const RodScratch& s, std::size_t q, double Ri,
                                                    double Rj, double& gx, double& gy, double& ti,
                                                    double& tj, bool& crossed) {
  const PairForce pf = pair_force({s.dx[q], s.dy[q]}, {s.uxi[q], s.uyi[q]}, s.ai[q], Ri,
                                  {s.uxj[q], s.uyj[q]}, s.aj[q], Rj, false);
  crossed = pf.contact && pf.crossed;
  if (!pf.contact || pf.crossed) return false;
  gx = pf.fx, gy = pf.fy, ti = pf.tau_i, tj = pf.tau_j;
  return true;
}

} // namespace shearjam::detail
