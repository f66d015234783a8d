#pragma once
// The imposed flow as a plain value (after ESPResSo's Lees-Edwards protocols): the strain of
// the box and the host's shear rate at integer step n, each computed exactly from n (never
// accumulated), so a resumed run sees the same numbers. Two families:
//  - simple shear along x (host velocity rate(t) y x_hat, Lees-Edwards boundaries): steady and
//    oscillatory; the drag of Eq. 13-15 takes the instantaneous rate;
//  - isotropic compression (host velocity -rate r, G = -rate 1, the box side shrinking as
//    L0 exp(-rate t)): the integrator works in box units, where the affine motion drops out
//    exactly, and the host exerts no torque (drag_general.hpp).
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

// L(t) = L0 exp(-rate t): the packing fraction grows as phi0 exp(2 rate t).
struct IsotropicCompression {
  double rate = 1e-4; // 1/t0
};

using Flow = std::variant<SteadyShear, OscillatoryShear, IsotropicCompression>;

// True for the flows that shear the box (Lees-Edwards); false for those that deform it.
inline bool flow_is_shear(const Flow& f) { return !std::holds_alternative<IsotropicCompression>(f); }

namespace detail {
// Phase 2 pi t/T with t = n dt reduced to [0, 2 pi) before the sine, so that its error does not
// grow with the number of cycles.
inline double phase(const OscillatoryShear& o, std::int64_t n, double dt) {
  const double t = static_cast<double>(n) * dt;
  return 2.0 * std::numbers::pi * (std::fmod(t, o.period) / o.period);
}
} // namespace detail

// Strain of the run after n steps of dt (the steady expression is the one the engine always
// used, so steady runs keep their bits): the shear strain, or the Hencky strain rate t of the
// compression (ln L0/L).
inline double flow_strain(const Flow& f, std::int64_t n, double dt) {
  if (const auto* s = std::get_if<SteadyShear>(&f)) return static_cast<double>(n) * s->rate * dt;
  if (const auto* c = std::get_if<IsotropicCompression>(&f))
    return static_cast<double>(n) * c->rate * dt;
  const auto& o = std::get<OscillatoryShear>(f);
  double sn, cs;
  sin_cos(detail::phase(o, n, dt), sn, cs);
  return o.amplitude * sn;
}

// Lees-Edwards strain of the box after n steps (0 for flows that do not shear).
inline double flow_shear_strain(const Flow& f, std::int64_t n, double dt) {
  return flow_is_shear(f) ? flow_strain(f, n, dt) : 0.0;
}

// Box side after n steps relative to the start (1 for shear flows; exp(-rate n dt), computed
// from n, for compression).
inline double flow_box_scale(const Flow& f, std::int64_t n, double dt) {
  if (const auto* c = std::get_if<IsotropicCompression>(&f))
    return std::exp(-c->rate * dt * static_cast<double>(n));
  return 1.0;
}

// Host shear rate at step n (1/t0); the compression rate for compression.
inline double flow_rate(const Flow& f, std::int64_t n, double dt) {
  if (const auto* s = std::get_if<SteadyShear>(&f)) return s->rate;
  if (const auto* c = std::get_if<IsotropicCompression>(&f)) return c->rate;
  const auto& o = std::get<OscillatoryShear>(f);
  double sn, cs;
  sin_cos(detail::phase(o, n, dt), sn, cs);
  return o.amplitude * (2.0 * std::numbers::pi / o.period) * cs;
}

// The flow's characteristic rate (1/t0): the rate of steady shear, amplitude * omega of
// oscillatory shear. Rates reported per unit of rate (the rotation rate) use it.
inline double flow_rate_scale(const Flow& f) {
  if (const auto* s = std::get_if<SteadyShear>(&f)) return s->rate;
  if (const auto* c = std::get_if<IsotropicCompression>(&f)) return c->rate;
  const auto& o = std::get<OscillatoryShear>(f);
  return o.amplitude * (2.0 * std::numbers::pi / o.period);
}

} // namespace shearjam
