#pragma once
// The imposed flow as a plain value (after ESPResSo's Lees-Edwards protocols): the strain of
// the box and the host's shear rate at integer step n, each computed exactly from n (never
// accumulated), so a resumed run sees the same numbers. Two families:
//  - simple shear along x (host velocity rate(t) y x_hat, Lees-Edwards boundaries): steady and
//    oscillatory; the drag of Eq. 13-15 takes the instantaneous rate;
//  - flows that deform the box with the host, G diagonal: isotropic compression (G = -rate 1,
//    the box side shrinking as L0 exp(-rate t)) and pure shear (G = diag(rate, -rate): the box
//    stretched along x as L0 exp(rate t) and shrunk along y as L0 exp(-rate t), area fixed).
//    The integrator works in box units, where the affine motion drops out exactly; the host
//    turns a rod only through its strain rate (drag_general.hpp: none under compression,
//    -e rate sin 2theta under pure shear).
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

// Extension along x, compression along y at rate eps_dot: Lx = L0 exp(rate t), Ly = L0
// exp(-rate t); the Hencky strain is rate t.
struct PureShear {
  double rate = 1e-4; // eps_dot, 1/t0
};

using Flow = std::variant<SteadyShear, OscillatoryShear, IsotropicCompression, PureShear>;

// True for the flows that shear the box (Lees-Edwards); false for those that deform it.
inline bool flow_is_shear(const Flow& f) {
  return std::holds_alternative<SteadyShear>(f) || std::holds_alternative<OscillatoryShear>(f);
}
// True for the flows whose configurations are sampled (the stress observables need a flow with
// a deviatoric strain rate: every flow but isotropic compression).
inline bool flow_samples(const Flow& f) {
  return !std::holds_alternative<IsotropicCompression>(f);
}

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
// compression (ln L0/L) and of pure shear (ln Lx/L0).
inline double flow_strain(const Flow& f, std::int64_t n, double dt) {
  if (const auto* s = std::get_if<SteadyShear>(&f)) return static_cast<double>(n) * s->rate * dt;
  if (const auto* c = std::get_if<IsotropicCompression>(&f))
    return static_cast<double>(n) * c->rate * dt;
  if (const auto* q = std::get_if<PureShear>(&f)) return static_cast<double>(n) * q->rate * dt;
  const auto& o = std::get<OscillatoryShear>(f);
  double sn, cs;
  sin_cos(detail::phase(o, n, dt), sn, cs);
  return o.amplitude * sn;
}

// Lees-Edwards strain of the box after n steps (0 for flows that do not shear).
inline double flow_shear_strain(const Flow& f, std::int64_t n, double dt) {
  return flow_is_shear(f) ? flow_strain(f, n, dt) : 0.0;
}

// Box sides after n steps relative to the start, computed from n: 1 for shear flows,
// exp(-rate n dt) for compression, exp(+-rate n dt) along x, y for pure shear.
struct BoxScale {
  double x = 1.0, y = 1.0;
};
inline BoxScale flow_box_scale(const Flow& f, std::int64_t n, double dt) {
  if (const auto* c = std::get_if<IsotropicCompression>(&f)) {
    const double s = std::exp(-c->rate * dt * static_cast<double>(n));
    return {s, s};
  }
  if (const auto* q = std::get_if<PureShear>(&f)) {
    const double h = q->rate * dt * static_cast<double>(n);
    return {std::exp(h), std::exp(-h)};
  }
  return {};
}

// Host shear rate at step n (1/t0); the compression rate for compression, eps_dot for pure
// shear.
inline double flow_rate(const Flow& f, std::int64_t n, double dt) {
  if (const auto* s = std::get_if<SteadyShear>(&f)) return s->rate;
  if (const auto* c = std::get_if<IsotropicCompression>(&f)) return c->rate;
  if (const auto* q = std::get_if<PureShear>(&f)) return q->rate;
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
  if (const auto* q = std::get_if<PureShear>(&f)) return q->rate;
  const auto& o = std::get<OscillatoryShear>(f);
  return o.amplitude * (2.0 * std::numbers::pi / o.period);
}

} // namespace shearjam
