#pragma once
// The imposed flow as a plain value (after ESPResSo's Lees-Edwards protocols): the strain of
// the box and the host's shear rate at integer step n, each computed exactly from n (never
// accumulated), so a resumed run sees the same numbers. Both flows are simple shear along x
// (host velocity rate(t) y x_hat, Lees-Edwards boundaries); the integrator asks only for these
// two functions, and the drag of Eq. 13-15 takes the instantaneous rate.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <variant>

#include "shearjam/trig.hpp"

namespace shearjam {

// gamma(t) = rate t.
struct SteadyShear {
  double rate = 1e-4; // 1/t0
};

// gamma(t) = amplitude sin(2 pi t / period), rate(t) = amplitude (2 pi / period) cos(...).
struct OscillatoryShear {
  double amplitude = 0.01; // gamma_0
  double period = 1e4;     // 2 pi / omega, t0
};

using Flow = std::variant<SteadyShear, OscillatoryShear>;

namespace detail {
// Phase 2 pi t/T with t = n dt reduced to [0, 2 pi) before the sine, so that its error does not
// grow with the number of cycles.
inline double phase(const OscillatoryShear& o, std::int64_t n, double dt) {
  const double t = static_cast<double>(n) * dt;
  return 2.0 * std::numbers::pi * (std::fmod(t, o.period) / o.period);
}
} // namespace detail

// Strain of the run after n steps of dt (the steady expression is the one the engine always
// used, so steady runs keep their bits).
inline double flow_strain(const Flow& f, std::int64_t n, double dt) {
  if (const auto* s = std::get_if<SteadyShear>(&f)) return static_cast<double>(n) * s->rate * dt;
  const auto& o = std::get<OscillatoryShear>(f);
  double sn, cs;
  sin_cos(detail::phase(o, n, dt), sn, cs);
  return o.amplitude * sn;
}

// Host shear rate at step n (1/t0).
inline double flow_rate(const Flow& f, std::int64_t n, double dt) {
  if (const auto* s = std::get_if<SteadyShear>(&f)) return s->rate;
  const auto& o = std::get<OscillatoryShear>(f);
  double sn, cs;
  sin_cos(detail::phase(o, n, dt), sn, cs);
  return o.amplitude * (2.0 * std::numbers::pi / o.period) * cs;
}

// The flow's characteristic rate (1/t0): the rate of steady shear, amplitude * omega of
// oscillatory shear. Rates reported per unit of rate (the rotation rate) use it.
inline double flow_rate_scale(const Flow& f) {
  if (const auto* s = std::get_if<SteadyShear>(&f)) return s->rate;
  const auto& o = std::get<OscillatoryShear>(f);
  return o.amplitude * (2.0 * std::numbers::pi / o.period);
}

} // namespace shearjam
