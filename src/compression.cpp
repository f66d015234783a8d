#include "shearjam/compression.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "shearjam/forces.hpp"
#include "shearjam/integrator.hpp"

namespace shearjam {

double phi_of(const Particles& p, double L) {
  double a = 0.0;
  for (double ai : p.area) a += ai;
  return a / (L * L);
}

void rescale_to(Particles& p, Box& box, NeighborList& nl, double phi) {
  const double L = box_length_for(p, phi), s = L / box.L;
  box.L = L;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x = p.x[i] * s, y = p.y[i] * s;
    box.wrap(x, y); // only round-off can carry a centre to x == L
    p.x[i] = x;
    p.y[i] = y;
  }
  nl.invalidate();
}

const char* to_string(JamOutcome o) {
  switch (o) {
  case JamOutcome::Jammed: return "jammed";
  case JamOutcome::TooManySteps: return "not jammed within jam.max_compressions steps";
  case JamOutcome::StepUnderflow:
    return "the packing-fraction step fell below 1e-15 phi with the energy still outside the "
           "window (it jumps across it: rearrangements at this phi)";
  case JamOutcome::Stopped: return "stopped";
  }
  return "?";
}

JamOutcome compress_quasistatic(Particles& p, Box& box, NeighborList& nl, const JamConfig& jc,
                                const FireParams& fp, QuasistaticState& st,
                                const std::function<void(const QuasistaticState&, const Particles&,
                                                         const Box&)>& on_minimized) {
  ForceField f;
  const double n = static_cast<double>(p.size());
  auto minimise = [&] {
    const FireResult r = fire_minimize(p, box, nl, 0.0, f, fp);
    if (r.stopped) return false;
    st.iterations += r.iterations;
    st.last_iterations = r.iterations;
    st.unconverged += !r.converged;
    st.energy = r.energy / n;
    st.max_force = r.max_force;
    st.minimized = true;
    on_minimized(st, p, box);
    return true;
  };
  if (!st.minimized && !minimise()) return JamOutcome::Stopped;
  for (;;) {
    if (st.energy >= jc.energy_low && st.energy <= jc.energy_high) return JamOutcome::Jammed;
    if (st.compressions >= jc.max_compressions) return JamOutcome::TooManySteps;
    // below the window: no overlap survives, grow; above it: overcompressed, shrink; the step
    // halves whenever the direction turns (O'Hern et al. 2003)
    const int want = st.energy < jc.energy_low ? +1 : -1;
    if (st.direction != 0 && want != st.direction) st.dphi *= 0.5;
    if (st.dphi < 1e-15 * st.phi) return JamOutcome::StepUnderflow;
    st.direction = want;
    st.phi += want * st.dphi;
    ++st.compressions;
    st.minimized = false;
    rescale_to(p, box, nl, st.phi);
    if (!minimise()) return JamOutcome::Stopped;
  }
}

namespace {

// Neighbour-list validity under isotropic compression, checked by the caller since the box
// side changes (NeighborList::valid assumes a fixed box): centres are tracked in box units
// s = r / L. Since the build at L_ref the centre separation D of a pair changed by at most
// shrink |D_ref| + L |ds_i| + L |ds_j| (shrink = 1 - L/L_ref), and a pair that can touch now
// had |D_ref| <= range / (1 - shrink); the spines turned by a_i |dtheta_i|. So no unlisted pair
// touches while shrink range / (1 - shrink) + 2 max_i (L |ds_i| + a_i |dtheta_i|) < skin.
struct CompressionList {
  std::vector<double> sx, sy, th;
  double L_ref = 0.0, range = 0.0, skin = 0.0;
  void build(const Particles& p, const Box& box, NeighborList& nl) {
    nl.build(p, box, 0.0);
    sx.resize(p.size());
    sy.resize(p.size());
    th = p.theta;
    for (std::size_t i = 0; i < p.size(); ++i) {
      sx[i] = p.x[i] / box.L;
      sy[i] = p.y[i] / box.L;
    }
    L_ref = box.L;
    range = nl.list_range(p);
    skin = nl.skin();
  }
  bool valid(const Particles& p, double L) const {
    if (L_ref == 0.0) return false;
    const double shrink = 1.0 - L / L_ref;
    double eps = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      double dx = p.x[i] / L - sx[i], dy = p.y[i] / L - sy[i];
      dx -= std::round(dx); // a centre that wrapped moved by a whole box
      dy -= std::round(dy);
      eps = std::max(eps, L * std::hypot(dx, dy) + p.a[i] * std::abs(p.theta[i] - th[i]));
    }
    return shrink * range / (1.0 - shrink) + 2.0 * eps < skin;
  }
};

void wrap_all(Particles& p, const Box& box) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x = p.x[i], y = p.y[i];
    if (y < 0.0 || y >= box.L || x < 0.0 || x >= box.L) {
      box.wrap(x, y);
      p.x[i] = x;
      p.y[i] = y;
    }
  }
}

} // namespace

RateCompression compress_at_rate(Particles& p, Box& box, NeighborList& nl, const JamConfig& jc,
                                 double dt, const volatile std::sig_atomic_t* stop,
                                 double phi_stop) {
  const std::size_t n = p.size();
  const double L0 = box.L, phi0 = phi_of(p, L0);
  // phi(n) = phi0 exp(2 rate n dt) must stay below phi_stop
  const auto n_max = static_cast<std::int64_t>(std::log(phi_stop / phi0) / (2.0 * jc.rate * dt));
  auto L_at = [&](std::int64_t k) { return L0 * std::exp(-jc.rate * dt * static_cast<double>(k)); };
  ForceField f;
  f.resize(n);
  ForceTotals tot;
  CompressionList cl;
  std::vector<double> x0(n), y0(n), th0(n), ux(n), uy(n), w(n);
  RateCompression rc;
  auto forces = [&](std::int64_t k, bool totals) {
    if (!cl.valid(p, box.L)) cl.build(p, box, nl);
    compute_forces(p, box, nl, f, tot, totals);
    if (tot.crossed > 0)
      throw BlowUp(fmt::format("compression: spines of particles {} and {} crossed at step {}",
                               tot.crossed_i, tot.crossed_j, k),
                   k, 0.0);
  };
  for (std::int64_t k = 0;; ++k) {
    box.L = L_at(k);
    forces(k, true);
    rc.steps = k;
    rc.phi = phi_of(p, box.L);
    rc.pressure = 0.5 * (tot.virial[0] + tot.virial[3]) / (box.L * box.L);
    if (rc.pressure > jc.pressure) {
      rc.reached = true;
      return rc;
    }
    if (k >= n_max) return rc;
    if (stop && *stop) {
      rc.stopped = true;
      return rc;
    }
    // Heun in box units s = r / L, where the affine host flow drops out: ds/dt = F / (A L).
    // With lambda = L(k+1)/L(k): predictor r' = lambda (r + dt F/A), corrector
    // r(k+1) = lambda r + dt/2 (lambda F1/A + F2/A).
    const double lambda = L_at(k + 1) / box.L;
    for (std::size_t i = 0; i < n; ++i) {
      x0[i] = p.x[i];
      y0[i] = p.y[i];
      th0[i] = p.theta[i];
      ux[i] = f.fx[i] / p.area[i];
      uy[i] = f.fy[i] / p.area[i];
      w[i] = f.tau[i] / (p.I[i] * p.area[i]);
      p.x[i] = lambda * (x0[i] + dt * ux[i]);
      p.y[i] = lambda * (y0[i] + dt * uy[i]);
      p.theta[i] = th0[i] + dt * w[i];
    }
    box.L = L_at(k + 1);
    wrap_all(p, box);
    forces(k, false);
    const double h = 0.5 * dt;
    for (std::size_t i = 0; i < n; ++i) {
      p.x[i] = lambda * x0[i] + h * (lambda * ux[i] + f.fx[i] / p.area[i]);
      p.y[i] = lambda * y0[i] + h * (lambda * uy[i] + f.fy[i] / p.area[i]);
      p.theta[i] = th0[i] + h * (w[i] + f.tau[i] / (p.I[i] * p.area[i]));
      if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.theta[i]))
        throw BlowUp(fmt::format("compression: non-finite coordinate at step {}", k), k, 0.0);
    }
    wrap_all(p, box);
  }
}

} // namespace shearjam
