#include "shearjam/forces.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "shearjam/contact.hpp"
#include "shearjam/multiversion.hpp"
#include "shearjam/trig.hpp"
#include "forces_blocks.hpp"
#include "pair_blocks.hpp"

namespace shearjam {

void ForceField::rows_outside_view() {
  throw std::logic_error("ForceField::rows: particles outside the block being finished");
}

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
// evaluations), over the whole list: pair_scatter.hpp's fused loop (the pair law a block of
// 64 pairs at a time, vectorised; the scatter in pair order) into rows of sums.
SHEARJAM_MULTIVERSION void pack_disks_all(const Particles& p, ForceField& f) {
  detail::pack_disks(0, p.size(), p.x.data(), p.y.data(), detail::radius_column(p, f.species),
                     f.disk_pack.data());
}

void disk_forces_blocked(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
                         ForceTotals& tot) {
  const std::size_t n = p.size();
  pack_disks_all(p, f);
  // (pair_sums holds zeros: take_rows)
  detail::disk_range(0, nl.pairs(), nl.first().data(), nl.nbr().data(), f.disk_pack.data(),
                     box.image(), f.pair_sums.data(), tot);
  detail::take_rows(f.pair_sums.data(), n, 2, f.fx.data(), f.fy.data(), nullptr);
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

// Rods, forces and torques only: the same fused loop over the whole list.
SHEARJAM_MULTIVERSION void pack_rods_all(const Particles& p, ForceField& f) {
  detail::pack_rods(0, p.size(), p.x.data(), p.y.data(), f.ux.data(), f.uy.data(),
                    detail::spine_column(p, f.species), detail::radius_column(p, f.species),
                    f.pack.data());
}

void rod_forces_blocked(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
                        ForceTotals& tot) {
  const std::size_t n = p.size();
  pack_rods_all(p, f);
  detail::rod_range(0, nl.pairs(), nl.first().data(), nl.nbr().data(), f.pack.data(), box.image(),
                    f.pair_sums.data(), tot);
  detail::take_rows(f.pair_sums.data(), n, 4, f.fx.data(), f.fy.data(), f.tau.data());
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
  f.disks = field_disks(f, p);
  if (f.disks) return; // disks: orientation enters neither forces nor drag
  sin_cos_array(p.theta.data(), f.uy.data(), f.ux.data(), n);
}

void compute_forces(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
                    ForceTotals& tot, bool want_totals, std::vector<ContactRecord>* contacts) {
  if (!want_totals && uses_blocks(f, p.size())) {
    if (contacts) contacts->clear();
    compute_forces_blocks(p, box, nl, f, tot);
    return;
  }
  tot = ForceTotals{};
  if (contacts) contacts->clear();
  const std::size_t n = p.size();
  spine_directions(p, f);
  if (!want_totals) { // the fused loops write every force (rods: every torque) themselves
    if (f.disks) {
      if (!torques_stay_zero(f)) std::fill(f.tau.begin(), f.tau.end(), 0.0);
      if (f.disk_pack.size() != n) f.disk_pack.resize(n); // once per run, not per step
      if (f.pair_sums.size() < kSumRow * n) f.pair_sums.resize(kSumRow * n);
      disk_forces_blocked(p, box, nl, f, tot);
    } else {
      if (f.pack.size() != n) f.pack.resize(n);
      if (f.pair_sums.size() < kSumRow * n) f.pair_sums.resize(kSumRow * n);
      rod_forces_blocked(p, box, nl, f, tot);
    }
    return;
  }
  std::fill(f.fx.begin(), f.fx.end(), 0.0);
  std::fill(f.fy.begin(), f.fy.end(), 0.0);
  std::fill(f.tau.begin(), f.tau.end(), 0.0);
  if (f.disks)
    disk_loop(p, box, nl, f, tot, contacts);
  else
    rod_loop(p, box, nl, f, tot, contacts);
}

void compute_forces_then(const Particles& p, const Box& box, const NeighborList& nl,
                         ForceField& f, ForceTotals& tot, const ChunkPass& then) {
  if (uses_blocks(f, p.size())) {
    compute_forces_blocks(p, box, nl, f, tot, &then);
    return;
  }
  compute_forces(p, box, nl, f, tot, false);
  if (tot.crossed == 0) for_chunks(p.size(), f.threads, then);
}

} // namespace shearjam
