#include "shearjam/forces.hpp"

#include <algorithm>
#include <cmath>

#include "shearjam/contact.hpp"
#include "shearjam/multiversion.hpp"
#include "shearjam/trig.hpp"
#include "pair_blocks.hpp"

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
  ImageBox b;
};
LoopView loop_view(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f) {
  return {nl.start().data(), nl.nbr().data(), p.x.data(),  p.y.data(),  p.R.data(),
          p.a.data(),        f.ux.data(),     f.uy.data(), f.fx.data(), f.fy.data(),
          f.tau.data(),      p.size(),        box.image()};
}

// Disks, forces only (the Heun predictor and every unsampled first stage: nearly all
// evaluations). The flat pair list is processed in blocks: disk_block computes the forces of a
// block in one dependency-free loop, which the compiler vectorises (the loads of x[j]
// assembled lane by lane; IEEE arithmetic per lane, so the numbers are those of the scalar
// code); a second loop scatters them to the two particles in pair order.
SHEARJAM_MULTIVERSION void disk_forces_blocked(const Particles& p, const Box& box,
                                               const NeighborList& nl, ForceField& f,
                                               ForceTotals& tot) {
  constexpr std::size_t B = detail::kPairBlock;
  alignas(64) double bgx[B], bgy[B];
  const std::int32_t* __restrict first = nl.first().data(), * __restrict nbr = nl.nbr().data();
  const double* __restrict x = p.x.data(), * __restrict y = p.y.data(), * __restrict R = p.R.data();
  double *fx = f.fx.data(), *fy = f.fy.data();
  PackedDisk* __restrict pk = f.disk_pack.data();
  detail::pack_disks(0, p.size(), x, y, R, pk);
  const std::size_t np = nl.pairs();
  const ImageBox b = box.image();
  for (std::size_t k0 = 0; k0 < np; k0 += B) {
    const std::size_t m = std::min(B, np - k0);
    const std::int32_t* __restrict I = first + k0, * __restrict J = nbr + k0;
    const std::int64_t coincident = detail::disk_block(m, I, J, pk, b, bgx, bgy);
    // The first particle's sum is carried in registers while I[q] stays the same (pairs are
    // grouped by it, and no other pair touches it meanwhile): the same additions in the same
    // order as fx[I[q]] += gx, without a store-to-load chain through memory (6% of a step).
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
      detail::locate_coincident(m, I, J, x, y, b, tot);
  }
}

// Disks, sampled evaluations: forces plus stress, energy, contact counts and records. The
// spine distance is the centre distance; contacts are all tip-tip.
SHEARJAM_MULTIVERSION void disk_loop(const Particles& p, const Box& box, const NeighborList& nl,
                                     ForceField& f, ForceTotals& tot,
                                     std::vector<ContactRecord>* rec) {
  const auto [start, nbr, x, y, R, a, ux, uy, fx, fy, tau, n, b] =
      loop_view(p, box, nl, f);
  double vir[4] = {0, 0, 0, 0}, energy = 0.0;
  std::int64_t contacts = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], Ri = R[i];
    double fxi = 0.0, fyi = 0.0;
    for (std::int32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::int32_t j = nbr[k];
      double dx = xi - x[j], dy = yi - y[j];
      Box::minimum_image(dx, dy, b);
      const double dij = Ri + R[j];
      const double r2 = dx * dx + dy * dy;
      // Branch-free: about half the listed pairs touch, so a branch here mispredicts often.
      // Coincident centres (r = 0) have no defined normal and are reported as a blow-up.
      const HarmonicContact h = harmonic_contact(r2, std::max(std::sqrt(r2), 1e-300), dij);
      const double overlap = h.overlap, c = h.c;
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
      energy += h.energy();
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

// Rods, forces and torques only: the same blocking as disk_forces_blocked. The spine distance
// (spine_distance, branch-free) and the force are evaluated for a whole block in one loop; a
// pair with nearly parallel spines (the side-side midpoint rule) or crossed spines is redone
// by the scalar kernel in the scatter pass, so every number equals pair_force's.
SHEARJAM_MULTIVERSION void rod_forces_blocked(const Particles& p, const Box& box,
                                              const NeighborList& nl, ForceField& f,
                                              ForceTotals& tot) {
  constexpr std::size_t B = detail::kPairBlock;
  detail::RodScratch s;
  alignas(64) double bfx[B], bfy[B], bti[B], btj[B];
  const std::int32_t* __restrict first = nl.first().data(), * __restrict nbr = nl.nbr().data();
  const double* __restrict x = p.x.data(), * __restrict y = p.y.data(), * __restrict R = p.R.data(), * __restrict a = p.a.data();
  const double* __restrict ux = f.ux.data(), * __restrict uy = f.uy.data();
  double *fx = f.fx.data(), *fy = f.fy.data(), *tau = f.tau.data();
  PackedParticle* __restrict pk = f.pack.data();
  detail::pack_rods(0, p.size(), x, y, ux, uy, a, R, pk);
  const std::size_t np = nl.pairs();
  const ImageBox b = box.image();
  for (std::size_t k0 = 0; k0 < np; k0 += B) {
    const std::size_t m = std::min(B, np - k0);
    const std::int32_t* __restrict I = first + k0, * __restrict J = nbr + k0;
    detail::rod_load(m, I, J, pk, s);
    detail::rod_block(static_cast<int>(m), b, s.dx, s.dy, s.uxi, s.uyi, s.uxj, s.uyj,
                      s.ai, s.aj, s.d, bfx, bfy, bti, btj, s.flag);
    // the first particle's sums in registers, as in disk_forces_blocked
    std::int32_t cur = I[0];
    double sx = fx[cur], sy = fy[cur], st = tau[cur];
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t i = I[q], j = J[q];
      if (i != cur) {
        fx[cur] = sx, fy[cur] = sy, tau[cur] = st;
        cur = i;
        sx = fx[i], sy = fy[i], st = tau[i];
      }
      double gx = bfx[q], gy = bfy[q], ti = bti[q], tj = btj[q];
      if (s.flag[q] == 2.0) [[unlikely]] {
        bool crossed = false;
        if (!detail::rod_redo(s, q, R[i], R[j], gx, gy, ti, tj, crossed)) {
          if (crossed && tot.crossed++ == 0) {
            tot.crossed_i = i;
            tot.crossed_j = j;
          }
          continue;
        }
      }
      // no branch on flag == 0: a pair out of contact adds exact zeros
      sx += gx;
      sy += gy;
      st += ti;
      fx[j] -= gx;
      fy[j] -= gy;
      tau[j] += tj;
    }
    fx[cur] = sx, fy[cur] = sy, tau[cur] = st;
  }
}

// Rods, sampled evaluations: forces, torques, stress, energy, contact types and records.
SHEARJAM_MULTIVERSION void rod_loop(const Particles& p, const Box& box, const NeighborList& nl,
                                    ForceField& f, ForceTotals& tot,
                                    std::vector<ContactRecord>* rec) {
  const auto [start, nbr, x, y, R, a, ux, uy, fx, fy, tau, n, b] =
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
      Box::minimum_image(dx, dy, b);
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

// How many a[i] are not zero: a count, not a short-circuit chain, and multiversioned, so it
// vectorises (inlined into compute_forces it stayed a scalar compare-and-cmov loop at baseline
// x86-64: 5% of a disk step at N = 1024).
SHEARJAM_MULTIVERSION std::size_t count_nonzero(const double* __restrict a, std::size_t n) {
  std::size_t c = 0;
  for (std::size_t i = 0; i < n; ++i) c += a[i] != 0.0;
  return c;
}

} // namespace

bool all_disks(const Particles& p) { return count_nonzero(p.a.data(), p.size()) == 0; }

void spine_directions(const Particles& p, ForceField& f) {
  const std::size_t n = p.size();
  f.disks = all_disks(p);
  if (f.disks) return; // disks: orientation enters neither forces nor drag
  sin_cos_array(p.theta.data(), f.uy.data(), f.ux.data(), n);
}

void compute_forces(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
                    ForceTotals& tot, bool want_totals, std::vector<ContactRecord>* contacts) {
  if (!want_totals && f.threads > 1 && p.size() >= f.parallel_min) {
    if (contacts) contacts->clear();
    compute_forces_threaded(p, box, nl, f, tot);
    return;
  }
  tot = ForceTotals{};
  if (contacts) contacts->clear();
  if (!want_totals) contacts = nullptr;
  std::fill(f.fx.begin(), f.fx.end(), 0.0);
  std::fill(f.fy.begin(), f.fy.end(), 0.0);
  std::fill(f.tau.begin(), f.tau.end(), 0.0);
  spine_directions(p, f);
  if (f.disks) {
    if (want_totals) {
      disk_loop(p, box, nl, f, tot, contacts);
      return;
    }
    if (f.disk_pack.size() != p.size()) f.disk_pack.resize(p.size()); // once per run
    disk_forces_blocked(p, box, nl, f, tot);
    return;
  }
  if (want_totals) {
    rod_loop(p, box, nl, f, tot, contacts);
    return;
  }
  if (f.pack.size() != p.size()) f.pack.resize(p.size()); // once per run, not per step
  rod_forces_blocked(p, box, nl, f, tot);
}

} // namespace shearjam
