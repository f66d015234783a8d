#include "shearjam/forces.hpp"

#include <algorithm>
#include <cmath>

#include "shearjam/contact.hpp"
#include "shearjam/multiversion.hpp"
#include "shearjam/trig.hpp"

namespace shearjam {
namespace {

// Raw pointers and box constants of one evaluation, unpacked into locals by each loop: locals,
// not members reached through references, since stores through fx/fy could alias those and
// force a reload of every one of them on every pair.
struct LoopView {
  const std::int32_t *start, *nbr;
  const double *x, *y, *R, *a, *ux, *uy;
  double *fx, *fy, *tau;
  std::size_t n;
  double L, inv_L, gL;
};
LoopView loop_view(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f) {
  return {nl.start().data(), nl.nbr().data(), p.x.data(),  p.y.data(),  p.R.data(),
          p.a.data(),        f.ux.data(),     f.uy.data(), f.fx.data(), f.fy.data(),
          f.tau.data(),      p.size(),        box.L,       1.0 / box.L, box.gamma * box.L};
}

// Disks, forces only (the Heun predictor and every unsampled first stage: nearly all
// evaluations). The flat pair list is processed in blocks of B pairs: one dependency-free loop
// loads both particles of each pair, applies the minimum image and computes the force, which
// the compiler vectorises (4 pairs per instruction in the x86-64-v3 clone, the loads of x[j]
// assembled lane by lane; IEEE arithmetic per lane, so the numbers are those of the scalar
// code); a second loop scatters the forces to the two particles in pair order.
SHEARJAM_MULTIVERSION void disk_forces_blocked(const Particles& p, const Box& box,
                                               const NeighborList& nl, ForceField& f,
                                               ForceTotals& tot) {
  constexpr std::size_t B = 64;
  alignas(64) double bgx[B], bgy[B];
  const std::int32_t* __restrict first = nl.first().data(), * __restrict nbr = nl.nbr().data();
  const double* __restrict x = p.x.data(), * __restrict y = p.y.data(), * __restrict R = p.R.data();
  double *fx = f.fx.data(), *fy = f.fy.data();
  const std::size_t np = nl.pairs();
  const double L = box.L, inv_L = 1.0 / box.L, gL = box.gamma * box.L;
  for (std::size_t k0 = 0; k0 < np; k0 += B) {
    const std::size_t m = std::min(B, np - k0);
    const std::int32_t* __restrict I = first + k0, * __restrict J = nbr + k0;
    std::int64_t coincident = 0;
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t i = I[q], j = J[q];
      double dx = x[i] - x[j], dy = y[i] - y[j];
      Box::minimum_image(dx, dy, L, inv_L, gL);
      const double r2 = dx * dx + dy * dy;
      // as in disk_loop: branch-free, one division, coincident centres reported as a blow-up
      const double inv = 1.0 / ((R[i] + R[j]) * std::max(std::sqrt(r2), 1e-300));
      const double overlap = std::max(0.0, 1.0 - r2 * inv);
      const double c = overlap * inv;
      bgx[q] = c * dx;
      bgy[q] = c * dy;
      coincident += r2 == 0.0;
    }
    for (std::size_t q = 0; q < m; ++q) {
      const double gx = bgx[q], gy = bgy[q];
      fx[I[q]] += gx;
      fy[I[q]] += gy;
      fx[J[q]] -= gx;
      fy[J[q]] -= gy;
    }
    if (coincident > 0) [[unlikely]] {
      for (std::size_t q = 0; q < m; ++q) {
        double dx = x[I[q]] - x[J[q]], dy = y[I[q]] - y[J[q]];
        Box::minimum_image(dx, dy, L, inv_L, gL);
        if (dx * dx + dy * dy == 0.0 && tot.crossed++ == 0) {
          tot.crossed_i = I[q];
          tot.crossed_j = J[q];
        }
      }
    }
  }
}

// Disks, sampled evaluations: forces plus stress, energy, contact counts and records. The
// spine distance is the centre distance; contacts are all tip-tip.
SHEARJAM_MULTIVERSION void disk_loop(const Particles& p, const Box& box, const NeighborList& nl,
                                     ForceField& f, ForceTotals& tot,
                                     std::vector<ContactRecord>* rec) {
  const auto [start, nbr, x, y, R, a, ux, uy, fx, fy, tau, n, L, inv_L, gL] =
      loop_view(p, box, nl, f);
  double vir[4] = {0, 0, 0, 0}, energy = 0.0;
  std::int64_t contacts = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], Ri = R[i];
    double fxi = 0.0, fyi = 0.0;
    for (std::int32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::int32_t j = nbr[k];
      double dx = xi - x[j], dy = yi - y[j];
      Box::minimum_image(dx, dy, L, inv_L, gL);
      const double dij = Ri + R[j];
      const double r2 = dx * dx + dy * dy;
      // Branch-free: about half the listed pairs touch, so a branch here mispredicts often.
      // Coincident centres (r = 0) have no defined normal and are reported as a blow-up.
      // One division: inv = 1/(dij r); overlap = 1 - r/dij = 1 - r^2 inv; |F|/r = overlap inv.
      const double inv = 1.0 / (dij * std::max(std::sqrt(r2), 1e-300));
      const double overlap = std::max(0.0, 1.0 - r2 * inv);
      const double c = overlap * inv;
      const double gx = c * dx, gy = c * dy;
      fxi += gx;
      fyi += gy;
      fx[j] -= gx;
      fy[j] -= gy;
      if (r2 == 0.0) [[unlikely]] {
        if (tot.crossed++ == 0) {
          tot.crossed_i = static_cast<std::int32_t>(i);
          tot.crossed_j = j;
        }
      }
      vir[0] += dx * gx;
      vir[1] += dx * gy;
      vir[2] += dy * gx;
      vir[3] += dy * gy;
      energy += 0.5 * overlap * overlap;
      contacts += overlap > 0.0;
      if (rec && overlap > 0.0)
        rec->push_back(
            {static_cast<std::int32_t>(i), j, ContactType::TipTip, dx, dy, gx, gy, 0.0, 0.0});
    }
    fx[i] += fxi;
    fy[i] += fyi;
  }
  for (int k = 0; k < 4; ++k) tot.virial[k] = vir[k];
  tot.energy = energy;
  tot.contacts = contacts;
  tot.by_type[0] = contacts;
}

// The vectorisable part of rod_forces_blocked for one block (inlined into each clone).
__attribute__((always_inline)) inline void
rod_block(int m, double L, double inv_L, double gL, double* __restrict bdx, double* __restrict bdy,
          const double* __restrict buxi, const double* __restrict buyi,
          const double* __restrict buxj, const double* __restrict buyj,
          const double* __restrict bai, const double* __restrict baj, const double* __restrict bd,
          double* __restrict bfx, double* __restrict bfy, double* __restrict bti,
          double* __restrict btj, double* __restrict bflag) {
  for (int q = 0; q < m; ++q) {
    double dx = bdx[q], dy = bdy[q];
    Box::minimum_image(dx, dy, L, inv_L, gL);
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
    const double r = std::sqrt(std::max(r2, 1e-300));
    const double inv = 1.0 / (dij * r);
    const double c = touch * ((1.0 - r2 * inv) * inv);
    const double gx = c * (dx + gs * uix - gt * ujx);
    const double gy = c * (dy + gs * uiy - gt * ujy);
    bfx[q] = gx;
    bfy[q] = gy;
    bti[q] = gs * (uix * gy - uiy * gx);
    btj[q] = -gt * (ujx * gy - ujy * gx);
    bflag[q] = (touch + crossed > 0.0) ? (special > 0.0 ? 2.0 : 1.0) : 0.0;
  }
}

// Rods, forces and torques only: the same blocking as disk_forces_blocked. The spine distance
// (spine_distance, branch-free) and the force are evaluated for a whole block in one loop; a
// pair with nearly parallel spines (the side-side midpoint rule) or crossed spines is redone
// by the scalar kernel in the scatter pass, so every number equals pair_force's.
SHEARJAM_MULTIVERSION void rod_forces_blocked(const Particles& p, const Box& box,
                                              const NeighborList& nl, ForceField& f,
                                              ForceTotals& tot) {
  constexpr std::size_t B = 64;
  alignas(64) double bdx[B], bdy[B], buxi[B], buyi[B], buxj[B], buyj[B], bai[B], baj[B], bd[B];
  alignas(64) double bfx[B], bfy[B], bti[B], btj[B];
  alignas(64) double bflag[B]; // 0: no contact, 1: contact, 2: redo with pair_force
  const std::int32_t* __restrict first = nl.first().data(), * __restrict nbr = nl.nbr().data();
  const double* __restrict x = p.x.data(), * __restrict y = p.y.data(), * __restrict R = p.R.data(), * __restrict a = p.a.data();
  const double* __restrict ux = f.ux.data(), * __restrict uy = f.uy.data();
  double *fx = f.fx.data(), *fy = f.fy.data(), *tau = f.tau.data();
  const std::size_t np = nl.pairs();
  const double L = box.L, inv_L = 1.0 / box.L, gL = box.gamma * box.L;
  for (std::size_t k0 = 0; k0 < np; k0 += B) {
    const std::size_t m = std::min(B, np - k0);
    const std::int32_t* __restrict I = first + k0, * __restrict J = nbr + k0;
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t i = I[q], j = J[q];
      bdx[q] = x[i] - x[j];
      bdy[q] = y[i] - y[j];
      buxi[q] = ux[i];
      buyi[q] = uy[i];
      buxj[q] = ux[j];
      buyj[q] = uy[j];
      bai[q] = a[i];
      baj[q] = a[j];
      bd[q] = R[i] + R[j];
    }
    rod_block(static_cast<int>(m), L, inv_L, gL, bdx, bdy, buxi, buyi, buxj, buyj, bai, baj, bd,
              bfx, bfy, bti, btj, bflag);
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t i = I[q], j = J[q];
      double gx = bfx[q], gy = bfy[q], ti = bti[q], tj = btj[q];
      if (bflag[q] == 2.0) [[unlikely]] {
        const PairForce pf = pair_force({bdx[q], bdy[q]}, {buxi[q], buyi[q]}, bai[q], R[i],
                                        {buxj[q], buyj[q]}, baj[q], R[j], false);
        if (!pf.contact) continue;
        if (pf.crossed) {
          if (tot.crossed++ == 0) {
            tot.crossed_i = i;
            tot.crossed_j = j;
          }
          continue;
        }
        gx = pf.fx, gy = pf.fy, ti = pf.tau_i, tj = pf.tau_j;
      }
      // no branch on bflag == 0: a pair out of contact adds exact zeros
      fx[i] += gx;
      fy[i] += gy;
      tau[i] += ti;
      fx[j] -= gx;
      fy[j] -= gy;
      tau[j] += tj;
    }
  }
}

// Rods, sampled evaluations: forces, torques, stress, energy, contact types and records.
SHEARJAM_MULTIVERSION void rod_loop(const Particles& p, const Box& box, const NeighborList& nl,
                                    ForceField& f, ForceTotals& tot,
                                    std::vector<ContactRecord>* rec) {
  const auto [start, nbr, x, y, R, a, ux, uy, fx, fy, tau, n, L, inv_L, gL] =
      loop_view(p, box, nl, f);
  double vir[4] = {0, 0, 0, 0}, energy = 0.0;
  std::int64_t by_type[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], Ri = R[i], ai = a[i];
    const Vec2 ui{ux[i], uy[i]};
    double fxi = 0.0, fyi = 0.0, ti = 0.0;
    for (std::int32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::int32_t j = nbr[k];
      double dx = xi - x[j], dy = yi - y[j];
      Box::minimum_image(dx, dy, L, inv_L, gL);
      const double reach = ai + a[j] + Ri + R[j];
      if (dx * dx + dy * dy >= reach * reach) continue;
      const PairForce pf = pair_force({dx, dy}, ui, ai, Ri, {ux[j], uy[j]}, a[j], R[j]);
      if (!pf.contact) continue;
      if (pf.crossed) {
        if (tot.crossed++ == 0) {
          tot.crossed_i = static_cast<std::int32_t>(i);
          tot.crossed_j = j;
        }
        continue;
      }
      fxi += pf.fx;
      fyi += pf.fy;
      ti += pf.tau_i;
      fx[j] -= pf.fx;
      fy[j] -= pf.fy;
      tau[j] += pf.tau_j;
      vir[0] += dx * pf.fx;
      vir[1] += dx * pf.fy;
      vir[2] += dy * pf.fx;
      vir[3] += dy * pf.fy;
      energy += pf.energy;
      ++by_type[static_cast<int>(pf.type)];
      if (rec)
        rec->push_back(
            {static_cast<std::int32_t>(i), j, pf.type, dx, dy, pf.fx, pf.fy, pf.s, pf.t});
    }
    fx[i] += fxi;
    fy[i] += fyi;
    tau[i] += ti;
  }
  for (int k = 0; k < 4; ++k) tot.virial[k] = vir[k];
  tot.energy = energy;
  for (int k = 0; k < 3; ++k) tot.by_type[k] = by_type[k];
  tot.contacts = by_type[0] + by_type[1] + by_type[2];
}

} // namespace

void spine_directions(const Particles& p, ForceField& f) {
  const std::size_t n = p.size();
  const double* __restrict a = p.a.data();
  std::size_t rods = 0; // a count, not a short-circuit chain, so the loop vectorises
  for (std::size_t i = 0; i < n; ++i) rods += a[i] != 0.0;
  f.disks = rods == 0;
  if (f.disks) return; // disks: orientation enters neither forces nor drag
  sin_cos_array(p.theta.data(), f.uy.data(), f.ux.data(), n);
}

void compute_forces(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
                    ForceTotals& tot, bool want_totals, std::vector<ContactRecord>* contacts) {
  tot = ForceTotals{};
  if (contacts) contacts->clear();
  if (!want_totals) contacts = nullptr;
  std::fill(f.fx.begin(), f.fx.end(), 0.0);
  std::fill(f.fy.begin(), f.fy.end(), 0.0);
  std::fill(f.tau.begin(), f.tau.end(), 0.0);
  spine_directions(p, f);
  if (f.disks) {
    want_totals ? disk_loop(p, box, nl, f, tot, contacts) : disk_forces_blocked(p, box, nl, f, tot);
    return;
  }
  want_totals ? rod_loop(p, box, nl, f, tot, contacts) : rod_forces_blocked(p, box, nl, f, tot);
}

} // namespace shearjam
