#include "shearjam/forces.hpp"

#include <cmath>

#include "shearjam/contact.hpp"

namespace shearjam {
namespace {

// The pair loops are compiled twice, for baseline x86-64 and for x86-64-v3 (AVX2, BMI), and
// the loader picks one per process. Results are bit-identical on both paths: -ffp-contract=off
// forbids FMA contraction (guarded by Build.NoFusedMultiplyAddContraction), and both use the
// same scalar IEEE double arithmetic.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(SHEARJAM_NO_MULTIVERSION)
#define SHEARJAM_MULTIVERSION __attribute__((target_clones("default", "arch=x86-64-v3")))
#else
#define SHEARJAM_MULTIVERSION
#endif

// Disks: the spine distance is the centre distance; contacts are all tip-tip.
template <bool Totals>
SHEARJAM_MULTIVERSION void disk_loop(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
               ForceTotals& tot, std::vector<ContactRecord>* rec) {
  const std::int32_t* start = nl.start().data();
  const std::int32_t* nbr = nl.nbr().data();
  const double *x = p.x.data(), *y = p.y.data(), *R = p.R.data();
  double *fx = f.fx.data(), *fy = f.fy.data();
  const std::size_t n = p.size();
  // Locals, not members reached through references: stores through fx/fy could alias those,
  // which would force a reload of every one of them on every pair.
  const double L = box.L, inv_L = 1.0 / box.L, gL = box.gamma * box.L;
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
      if constexpr (Totals) {
        vir[0] += dx * gx;
        vir[1] += dx * gy;
        vir[2] += dy * gx;
        vir[3] += dy * gy;
        energy += 0.5 * overlap * overlap;
        contacts += overlap > 0.0;
        if (rec && overlap > 0.0)
          rec->push_back({static_cast<std::int32_t>(i), j, ContactType::TipTip, dx, dy, gx, gy,
                          0.0, 0.0});
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
  }
  for (int k = 0; k < 4; ++k) tot.virial[k] = vir[k];
  tot.energy = energy;
  tot.contacts = contacts;
  tot.by_type[0] = contacts;
}

template <bool Totals>
SHEARJAM_MULTIVERSION void rod_loop(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
              ForceTotals& tot, std::vector<ContactRecord>* rec) {
  const std::int32_t* start = nl.start().data();
  const std::int32_t* nbr = nl.nbr().data();
  const double *x = p.x.data(), *y = p.y.data(), *R = p.R.data(), *a = p.a.data();
  const double *ux = f.ux.data(), *uy = f.uy.data();
  double *fx = f.fx.data(), *fy = f.fy.data(), *tau = f.tau.data();
  const std::size_t n = p.size();
  const double L = box.L, inv_L = 1.0 / box.L, gL = box.gamma * box.L; // locals: see disk_loop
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
      const PairForce pf = pair_force({dx, dy}, ui, ai, Ri, {ux[j], uy[j]}, a[j], R[j], Totals);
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
      if constexpr (Totals) {
        vir[0] += dx * pf.fx;
        vir[1] += dx * pf.fy;
        vir[2] += dy * pf.fx;
        vir[3] += dy * pf.fy;
        energy += pf.energy;
        ++by_type[static_cast<int>(pf.type)];
        if (rec)
          rec->push_back({static_cast<std::int32_t>(i), j, pf.type, dx, dy, pf.fx, pf.fy, pf.s,
                          pf.t});
      }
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
  f.disks = true;
  for (std::size_t i = 0; i < n; ++i) f.disks = f.disks && p.a[i] == 0.0;
  if (f.disks) return; // disks: orientation enters neither forces nor drag
  for (std::size_t i = 0; i < n; ++i) ::sincos(p.theta[i], &f.uy[i], &f.ux[i]);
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
    want_totals ? disk_loop<true>(p, box, nl, f, tot, contacts)
                : disk_loop<false>(p, box, nl, f, tot, nullptr);
    return;
  }
  want_totals ? rod_loop<true>(p, box, nl, f, tot, contacts)
              : rod_loop<false>(p, box, nl, f, tot, nullptr);
}

} // namespace shearjam
