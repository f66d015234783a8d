#include "shearjam/compression.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>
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
  const double L = box_length_for(p, phi), s = L / box.Lx; // the box is square
  box.set_square(L);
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
  case JamOutcome::Unconverged:
    return "the minimisation at the last phi did not reach jam.force_tol within 5 rounds of "
           "jam.max_iterations with its energy in the window (no mechanical equilibrium: raise "
           "jam.max_iterations)";
  case JamOutcome::Stopped: return "stopped";
  }
  return "?";
}

JamOutcome compress_quasistatic(
    Particles& p, Box& box, NeighborList& nl, const JamConfig& jc, const FireParams& fp,
    QuasistaticState& st,
    const std::function<void(const QuasistaticState&, const Particles&, const Box&)>& on_minimized,
    const MinimisationHooks& hooks) {
  ForceField f;
  const double n = static_cast<double>(p.size());
  FireParams fr = fp;
  if (hooks.on_progress)
    fr.on_progress = [&](const FireProgress& m) { hooks.on_progress(st, p, box, m); };
  // from: the FIRE state to continue st.round from (a resumed checkpoint), else from rest
  auto minimise = [&](const FireProgress* from) {
    if (!from) {
      st.last_iterations = 0;
      st.round = 1;
    }
    for (;; ++st.round) { // rounds: kMinimiseRounds (compression.hpp)
      fr.resume = from;
      from = nullptr; // a later round starts from rest
      const FireResult r = fire_minimize(p, box, nl, 0.0, f, fr);
      if (r.stopped) return false;
      st.iterations += r.iterations;
      st.last_iterations += r.iterations;
      st.energy = r.energy / n;
      st.max_force = r.max_force;
      st.last_converged = r.converged;
      if (r.converged || st.energy < jc.energy_low || st.round >= kMinimiseRounds) break;
    }
    st.round = 0;
    st.unconverged += !st.last_converged;
    st.minimized = true;
    on_minimized(st, p, box);
    return true;
  };
  if (hooks.resume && (st.minimized || st.round < 1))
    throw std::invalid_argument("compress_quasistatic: a FIRE state to resume, but no "
                                "minimisation in progress in the quasistatic state");
  if (!st.minimized && !minimise(hooks.resume)) return JamOutcome::Stopped;
  for (;;) {
    if (st.energy >= jc.energy_low && st.energy <= jc.energy_high)
      return st.last_converged ? JamOutcome::Jammed : JamOutcome::Unconverged;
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
    if (!minimise(nullptr)) return JamOutcome::Stopped;
  }
}

RateCompression compress_at_rate(Particles& p, Box& box, NeighborList& nl, const JamConfig& jc,
                                 double dt, const volatile std::sig_atomic_t* stop,
                                 double phi_stop) {
  const double phi0 = phi_of(p, box.Lx);
  // phi(n) = phi0 exp(2 rate n dt) must stay below phi_stop
  const auto n_max = static_cast<std::int64_t>(std::log(phi_stop / phi0) / (2.0 * jc.rate * dt));
  // The model's dynamics under the flow G = -rate 1 (flow.hpp): Heun in box units, where the
  // affine host motion drops out exactly.
  Heun heun(dt, Flow{IsotropicCompression{jc.rate}}, p);
  heun.set_box_length_origin(box.Lx);
  box.gamma = 0.0;
  nl.invalidate();
  RateCompression rc;
  for (std::int64_t k = 0;; ++k) {
    try {
      heun.begin(p, box, nl, k);
    } catch (const BlowUp& e) {
      throw BlowUp(fmt::format("compression: {}", e.what()), k, 0.0);
    }
    const ForceTotals& tot = heun.totals();
    rc.steps = k;
    rc.phi = phi_of(p, box.Lx);
    rc.pressure = 0.5 * (tot.virial[0] + tot.virial[3]) / box.area();
    if (rc.pressure > jc.pressure) {
      rc.reached = true;
      return rc;
    }
    if (k >= n_max) return rc;
    if (stop && *stop) {
      rc.stopped = true;
      return rc;
    }
    try {
      heun.finish(p, box, nl, k);
    } catch (const BlowUp& e) {
      throw BlowUp(fmt::format("compression: {}", e.what()), k, 0.0);
    }
  }
}

} // namespace shearjam
