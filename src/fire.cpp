#include "shearjam/fire.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>
#include <vector>

#include "shearjam/endpoint_contact.hpp"
#include "shearjam/integrator.hpp"
#include "shearjam/line_contacts.hpp"
#include "shearjam/multiversion.hpp"

namespace shearjam {

namespace {

// The largest squared generalised force over [0, n): max(|F_i|^2, tau_i^2 / I_i). Eight running
// maxima, each over every eighth particle, so that the loop (and its division) vectorises; a
// maximum is exact in any order, and none of these non-negative values is -0 or NaN (a NaN is
// skipped by either form of the select), so the result is the one of the plain loop.
SHEARJAM_MULTIVERSION double max_force2(std::size_t n, const double* __restrict fx,
                                        const double* __restrict fy, const double* __restrict tau,
                                        const double* __restrict I) {
  constexpr std::size_t L = 8;
  double m[L] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + L <= n; i += L)
    for (std::size_t l = 0; l < L; ++l) {
      const double t = tau[i + l] * tau[i + l] / I[i + l];
      const double f2 = fx[i + l] * fx[i + l] + fy[i + l] * fy[i + l];
      const double v = f2 < t ? t : f2;
      m[l] = m[l] < v ? v : m[l];
    }
  double m2 = 0.0;
  for (; i < n; ++i) {
    const double t = tau[i] * tau[i] / I[i];
    m2 = std::max(m2, std::max(fx[i] * fx[i] + fy[i] * fy[i], t));
  }
  for (double x : m) m2 = std::max(m2, x);
  return m2;
}

} // namespace

double max_generalized_force(const Particles& p, const ForceField& f) {
  return std::sqrt(max_force2(p.size(), f.fx.data(), f.fy.data(), f.tau.data(), p.I.data()));
}

namespace {

// The minimiser's state: its progress (velocities of the generalised coordinates, step,
// mixing; from rest or from a resumed state) and 1/l_i.
struct FireState {
  FireProgress m;
  std::vector<double>& vx; // = m.vx, m.vy, m.vw (the names the loop uses)
  std::vector<double>& vy;
  std::vector<double>& vw;
  std::vector<double> inv_l;
  FireState(const Particles& p, const FireParams& par)
      : vx(m.vx), vy(m.vy), vw(m.vw), inv_l(p.size()) {
    for (std::size_t i = 0; i < p.size(); ++i) inv_l[i] = 1.0 / (kRotationScale * std::sqrt(p.I[i]));
    if (par.resume) {
      if (par.resume->vx.size() != p.size() || par.resume->vy.size() != p.size() ||
          par.resume->vw.size() != p.size())
        throw std::invalid_argument("fire_minimize: resumed state of another particle count");
      m = *par.resume;
    } else {
      m.dt = par.dt_start;
      m.alpha = par.alpha_start;
      for (auto* v : {&m.vx, &m.vy, &m.vw}) v->assign(p.size(), 0.0);
    }
  }
  FireState(const FireState&) = delete;
  FireState& operator=(const FireState&) = delete;
};

void evaluate(const Particles& p, const Box& box, NeighborList& nl, double g, ForceField& f,
              ForceTotals& tot, bool totals, std::int64_t it, MinimiserLaw law) {
  nl.update(p, box, g);
  if (law == MinimiserLaw::Endpoints)
    compute_forces_endpoints(p, box, nl, f, tot); // always with its totals
  else
    compute_forces(p, box, nl, f, tot, totals);
  if (tot.crossed > 0)
    throw BlowUp(fmt::format("minimisation: spines of particles {} and {} crossed at iteration {}",
                             tot.crossed_i, tot.crossed_j, it),
                 it, 0.0);
}

// Every particle moved by h times its generalised velocity: free loops over raw non-aliasing
// pointers, so they vectorise (the same operations as one loop per particle); returns how
// many left the primary cell.
SHEARJAM_MULTIVERSION std::size_t advance(std::size_t n, double h, double Lx, double Ly,
                                          double* __restrict x, double* __restrict y,
                                          double* __restrict th, const double* __restrict vx,
                                          const double* __restrict vy, const double* __restrict vw,
                                          const double* __restrict inv_l) {
  std::size_t out = 0; // a count, not a branch
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = x[i] + h * vx[i];
    y[i] = y[i] + h * vy[i];
    th[i] += h * vw[i] * inv_l[i];
    out += (y[i] < 0.0) | (y[i] >= Ly) | (x[i] < 0.0) | (x[i] >= Lx);
  }
  return out;
}

// FIRE's mixing, v = (1 - a) v + mix F for every particle; returns the largest
// max(vx^2 + vy^2, vw^2). Vectorised like max_force2 (eight running maxima: the same maximum).
SHEARJAM_MULTIVERSION double mix_velocities(std::size_t n, double a, double mix,
                                            double* __restrict vx, double* __restrict vy,
                                            double* __restrict vw, const double* __restrict fx,
                                            const double* __restrict fy,
                                            const double* __restrict tau,
                                            const double* __restrict inv_l) {
  constexpr std::size_t L = 8;
  double m[L] = {0, 0, 0, 0, 0, 0, 0, 0};
  auto one = [&](std::size_t i) {
    vx[i] = (1.0 - a) * vx[i] + mix * fx[i];
    vy[i] = (1.0 - a) * vy[i] + mix * fy[i];
    vw[i] = (1.0 - a) * vw[i] + mix * tau[i] * inv_l[i];
    const double v2 = vx[i] * vx[i] + vy[i] * vy[i], w2 = vw[i] * vw[i];
    return v2 < w2 ? w2 : v2;
  };
  std::size_t i = 0;
  for (; i + L <= n; i += L)
    for (std::size_t l = 0; l < L; ++l) {
      const double v = one(i + l);
      m[l] = m[l] < v ? v : m[l];
    }
  double m2 = 0.0;
  for (; i < n; ++i) m2 = std::max(m2, one(i));
  for (double x : m) m2 = std::max(m2, x);
  return m2;
}

// Moves every particle by h times its generalised velocity and wraps it into the box (the
// rare particles that left it, in increasing index).
void move(Particles& p, const Box& box, NeighborList& nl, double g, const FireState& s, double h) {
  const double Lx = box.Lx, Ly = box.Ly;
  if (advance(p.size(), h, Lx, Ly, p.x.data(), p.y.data(), p.theta.data(), s.vx.data(), s.vy.data(),
              s.vw.data(), s.inv_l.data()) == 0)
    return;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x = p.x[i], y = p.y[i];
    if (y < 0.0 || y >= Ly || x < 0.0 || x >= Lx) {
      const Box::Shift sh = box.wrap(x, y);
      nl.on_wrap(i, sh.ny, sh.nx, box, g);
      p.x[i] = x;
      p.y[i] = y;
    }
  }
}

} // namespace

FireResult fire_minimize(Particles& p, const Box& box, NeighborList& nl, double g, ForceField& f,
                         const FireParams& par) {
  const std::size_t n = p.size();
  f.resize(n);
  FireState s(p, par);
  FireResult r;
  // dt, mixing a, the last move's step (undone by half on an uphill move), uphill counter
  double &dt = s.m.dt, &a = s.m.alpha, &last_h = s.m.last_h;
  int& n_pos = s.m.n_pos;
  const std::int64_t it0 = s.m.it;
  std::vector<ContactRecord> rec;
  // the residual with line contacts, from a sampled evaluation of the current configuration
  auto line_residual = [&] {
    ForceTotals tot;
    compute_forces(p, box, nl, f, tot, true, &rec);
    return line_contact_residual(p, f, rec).max_force;
  };
  for (std::int64_t it = it0;; ++it) {
    if (par.on_progress && it != it0 && par.progress_every > 0 && it % par.progress_every == 0) {
      s.m.it = it;
      par.on_progress(s.m);
    }
    const bool check_energy =
        (par.energy_floor > 0.0 || par.force_scale_energy > 0.0) && (it & 63) == 0;
    evaluate(p, box, nl, g, f, r.totals, check_energy, it, par.law);
    r.iterations = it;
    r.max_force = max_generalized_force(p, f);
    // the scaled tolerance only where the energy is that of this configuration
    const double tol =
        check_energy && par.force_scale_energy > 0.0
            ? par.force_tol * std::max(1.0, std::sqrt(r.totals.energy / (static_cast<double>(n) *
                                                                         par.force_scale_energy)))
            : par.force_tol;
    if (par.line_contacts && par.law == MinimiserLaw::Paper && r.max_force >= par.force_tol &&
        ((it & 1023) == 0 || it >= par.max_iterations)) {
      const double lr = line_residual();
      if (lr < par.force_tol) {
        r.max_force = lr;
        r.converged = true;
        break;
      }
    }
    if (r.max_force < tol ||
        (check_energy && r.totals.energy < par.energy_floor * static_cast<double>(n))) {
      r.converged = true;
      break;
    }
    if (it >= par.max_iterations) break;
    if (par.stop && *par.stop) {
      if (par.on_progress) { // the state at the top of this iteration: nothing moved since
        s.m.it = it;
        par.on_progress(s.m);
      }
      r.stopped = true;
      return r;
    }
    double P = 0.0, vv = 0.0, ff = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double fw = f.tau[i] * s.inv_l[i];
      P += f.fx[i] * s.vx[i] + f.fy[i] * s.vy[i] + fw * s.vw[i];
    }
    if (P > 0.0) {
      if (++n_pos > par.n_delay) {
        dt = std::min(dt * par.f_inc, par.dt_max);
        a *= par.f_alpha;
      }
    } else {
      n_pos = 0;
      if (it > par.n_delay) dt = std::max(dt * par.f_dec, par.dt_min);
      a = par.alpha_start;
      move(p, box, nl, g, s, -0.5 * last_h); // step back half of the uphill move
      std::fill(s.vx.begin(), s.vx.end(), 0.0);
      std::fill(s.vy.begin(), s.vy.end(), 0.0);
      std::fill(s.vw.begin(), s.vw.end(), 0.0);
    }
    // semi-implicit Euler: v += dt F, then the FIRE mixing towards the force direction
    double vmax2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double fw = f.tau[i] * s.inv_l[i];
      s.vx[i] += dt * f.fx[i];
      s.vy[i] += dt * f.fy[i];
      s.vw[i] += dt * fw;
      vv += s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vw[i] * s.vw[i];
      ff += f.fx[i] * f.fx[i] + f.fy[i] * f.fy[i] + fw * fw;
    }
    const double mix = ff > 0.0 ? a * std::sqrt(vv / ff) : 0.0;
    vmax2 = mix_velocities(n, a, mix, s.vx.data(), s.vy.data(), s.vw.data(), f.fx.data(),
                           f.fy.data(), f.tau.data(), s.inv_l.data());
    // no particle moves more than max_move in one iteration
    const double vmax = std::sqrt(vmax2);
    const double h = vmax * dt > par.max_move ? par.max_move / vmax : dt;
    move(p, box, nl, g, s, h);
    last_h = h;
  }
  evaluate(p, box, nl, g, f, r.totals, true, r.iterations, par.law);
  r.energy = r.totals.energy;
  return r;
}

} // namespace shearjam
