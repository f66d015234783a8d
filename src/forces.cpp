#include "shearjam/forces.hpp"

#include <cmath>

#include "shearjam/contact.hpp"

namespace shearjam {
namespace {

// Disks: the spine distance is the centre distance; contacts are all tip-tip.
template <bool Totals>
void disk_loop(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
               ForceTotals& tot) {
  const std::int32_t* start = nl.start().data();
  const std::int32_t* nbr = nl.nbr().data();
  const double *x = p.x.data(), *y = p.y.data(), *R = p.R.data();
  double *fx = f.fx.data(), *fy = f.fy.data();
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], Ri = R[i];
    double fxi = 0.0, fyi = 0.0;
    for (std::int32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::int32_t j = nbr[k];
      double dx = xi - x[j], dy = yi - y[j];
      box.minimum_image(dx, dy);
      const double dij = Ri + R[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= dij * dij) continue;
      if (r2 == 0.0) {
        if (tot.crossed++ == 0) {
          tot.crossed_i = static_cast<std::int32_t>(i);
          tot.crossed_j = j;
        }
        continue;
      }
      const double r = std::sqrt(r2);
      const double overlap = 1.0 - r / dij;
      const double c = overlap / (dij * r); // |F| / r
      const double gx = c * dx, gy = c * dy;
      fxi += gx;
      fyi += gy;
      fx[j] -= gx;
      fy[j] -= gy;
      if constexpr (Totals) {
        tot.virial[0] += dx * gx;
        tot.virial[1] += dx * gy;
        tot.virial[2] += dy * gx;
        tot.virial[3] += dy * gy;
        tot.energy += 0.5 * overlap * overlap;
        ++tot.contacts;
        ++tot.by_type[0];
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
  }
}

template <bool Totals>
void rod_loop(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
              ForceTotals& tot) {
  const std::int32_t* start = nl.start().data();
  const std::int32_t* nbr = nl.nbr().data();
  const double *x = p.x.data(), *y = p.y.data(), *R = p.R.data(), *a = p.a.data();
  const double *ux = f.ux.data(), *uy = f.uy.data();
  double *fx = f.fx.data(), *fy = f.fy.data(), *tau = f.tau.data();
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], Ri = R[i], ai = a[i];
    const Vec2 ui{ux[i], uy[i]};
    double fxi = 0.0, fyi = 0.0, ti = 0.0;
    for (std::int32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::int32_t j = nbr[k];
      double dx = xi - x[j], dy = yi - y[j];
      box.minimum_image(dx, dy);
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
      if constexpr (Totals) {
        tot.virial[0] += dx * pf.fx;
        tot.virial[1] += dx * pf.fy;
        tot.virial[2] += dy * pf.fx;
        tot.virial[3] += dy * pf.fy;
        tot.energy += pf.energy;
        ++tot.contacts;
        ++tot.by_type[static_cast<int>(pf.type)];
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
    tau[i] += ti;
  }
}

} // namespace

void compute_forces(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
                    ForceTotals& tot, bool want_totals) {
  const std::size_t n = p.size();
  tot = ForceTotals{};
  std::fill(f.fx.begin(), f.fx.end(), 0.0);
  std::fill(f.fy.begin(), f.fy.end(), 0.0);
  std::fill(f.tau.begin(), f.tau.end(), 0.0);
  bool disks = true;
  for (std::size_t i = 0; i < n; ++i) disks = disks && p.a[i] == 0.0;
  if (disks) {
    want_totals ? disk_loop<true>(p, box, nl, f, tot) : disk_loop<false>(p, box, nl, f, tot);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    f.ux[i] = std::cos(p.theta[i]);
    f.uy[i] = std::sin(p.theta[i]);
  }
  want_totals ? rod_loop<true>(p, box, nl, f, tot) : rod_loop<false>(p, box, nl, f, tot);
}

} // namespace shearjam
