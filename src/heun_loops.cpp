// The per-particle loops of a Heun step (heun_loops.hpp).
#include "heun_loops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shearjam/multiversion.hpp"

namespace shearjam::detail {
namespace {

// overdamped_velocities for particles [b, e), into vx[0 .. e - b) (and vy, w). Pure = false: simple
// shear at `rate` (Eq. 18-19); Pure = true: pure shear at eps_dot = `rate` in box units (no affine
// term; the host turns a rod at -e eps_dot sin 2theta, drag_general.hpp). Separate instances, so
// that the simple-shear loop is the one it always was. Typed: 1/A, I and e by type (m.species).
// Check (simple shear): also how many particles exceed the move bound's limits (lim).
template <bool Pure, bool Typed, bool Check = false>
SHEARJAM_MULTIVERSION std::size_t velocities_range(const Particles& p, const Mobility& m,
                                                   const ForceField& f, double rate,
                                                   std::size_t b, std::size_t e_,
                                                   double* __restrict vx, double* __restrict vy,
                                                   double* __restrict w,
                                                   const MoveLimits& lim = {}) {
  // Raw, non-aliasing pointers: through the vectors' members every store to vx could change
  // them, which keeps the loop from vectorising.
  // (the forces of particle i at [i - b]: the arrays of N, or a one-sweep block's scratch)
  const ForceRows r = f.rows(b, e_);
  const double *__restrict y = p.y.data(), *__restrict I = p.I.data(),
               *__restrict inv_area = m.inv_area.data(), *__restrict e = m.e.data(),
               *__restrict fx = r.fx, *__restrict fy = r.fy, *__restrict tau = r.tau,
               *__restrict ux = r.ux, *__restrict uy = r.uy;
  const ByType<Typed> c_ia(p.type.data(), m.species.inv_area), c_I(p.type.data(), m.species.I),
      c_e(p.type.data(), m.species.e);
  const double* __restrict th = p.theta.data();
  const double disks = f.disks ? 0.0 : 1.0;
  std::size_t far = 0;
  for (std::size_t i = b; i < e_; ++i) {
    const double inv_a = c_ia(inv_area, i), Ii = c_I(I, i), ei = c_e(e, i);
    if constexpr (Pure) {
      vx[i - b] = fx[i - b] * inv_a;
      vy[i - b] = fy[i - b] * inv_a;
      // sin 2theta = 2 ux uy from the pair loop's spine directions (unset for disks: e = 0)
      const double s2 = disks * (2.0 * ux[i - b] * uy[i - b]);
      w[i - b] = -rate * ei * s2 + tau[i - b] * inv_a / Ii;
    } else {
      const double u = fx[i - b] * inv_a, v = fy[i - b] * inv_a; // (the non-affine part)
      vx[i - b] = rate * y[i] + u;
      vy[i - b] = v;
      // f(theta) of Eq. 15 with cos 2theta = ux^2 - uy^2 from the pair loop's spine directions
      // (unset for disks, whose f is 1/2).
      const double c2 = disks * (ux[i - b] * ux[i - b] - uy[i - b] * uy[i - b]);
      const double wi = -rate * drag_f_e(c2, ei) + tau[i - b] * inv_a / Ii;
      w[i - b] = wi;
      if constexpr (Check)
        far += !(u * u + v * v < lim.u2) | !(std::abs(wi) < lim.w) | !(std::abs(th[i]) < lim.th);
    }
  }
  return far;
}

// Simple shear of disks (f.disks): what velocities_range<false> computes for them, without
// the five arrays and the division that give exactly their constant angular velocity
// (disk_spin), and without w when Spin is false (the caller turns the angles itself).
// Check: also how many particles exceed the move bound's limits (lim; the angles enter no
// disk's count).
template <bool Spin, bool Typed, bool Check = false>
SHEARJAM_MULTIVERSION std::size_t velocities_disks(const Particles& p, const Mobility& m,
                                                   const ForceField& f, double rate,
                                                   std::size_t b, std::size_t e_,
                                                   double* __restrict vx, double* __restrict vy,
                                                   double* __restrict w,
                                                   const MoveLimits& lim = {}) {
  const ForceRows r = f.rows(b, e_);
  const double *__restrict y = p.y.data(), *__restrict inv_area = m.inv_area.data(),
               *__restrict fx = r.fx, *__restrict fy = r.fy;
  const ByType<Typed> c_ia(p.type.data(), m.species.inv_area);
  const double w0 = disk_spin(rate);
  std::size_t far = 0;
  for (std::size_t i = b; i < e_; ++i) {
    const double inv_a = c_ia(inv_area, i);
    const double u = fx[i - b] * inv_a, v = fy[i - b] * inv_a; // (the non-affine part)
    vx[i - b] = rate * y[i] + u;
    vy[i - b] = v;
    if constexpr (Spin) w[i - b] = w0;
    if constexpr (Check)
      far += !(u * u + v * v < lim.u2);
  }
  return far;
}

// turn_angles' loop, with and without the angles already turned.
template <bool Except>
SHEARJAM_MULTIVERSION std::size_t turn_constant(std::size_t n, double h, double w1, double w2,
                                                double* __restrict q,
                                                const unsigned char* __restrict done) {
  constexpr double kMax = std::numeric_limits<double>::max();
  const double turn = h * (w1 + w2);
  std::size_t nonfinite = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = q[i] + turn;
    if constexpr (Except)
      q[i] = done[i] != 0 ? q[i] : t;
    else
      q[i] = t;
    nonfinite += !(std::abs(q[i]) <= kMax);
  }
  return nonfinite;
}

} // namespace

std::size_t velocities_chunk(const Particles& p, const Mobility& m, const ForceField& f,
                             double rate, double pure_rate, std::size_t b, std::size_t e,
                             double* vx, double* vy, double* w, const MoveLimits* lim) {
  const bool typed = m.species.on;
  if (pure_rate != 0.0) { // (no move bound: its limits are for simple shear, so all exceed them)
    typed ? velocities_range<true, true>(p, m, f, pure_rate, b, e, vx, vy, w)
          : velocities_range<true, false>(p, m, f, pure_rate, b, e, vx, vy, w);
    return lim ? e - b : 0;
  }
  if (f.disks) {
    if (lim)
      return typed ? velocities_disks<true, true, true>(p, m, f, rate, b, e, vx, vy, w, *lim)
                   : velocities_disks<true, false, true>(p, m, f, rate, b, e, vx, vy, w, *lim);
    return typed ? velocities_disks<true, true>(p, m, f, rate, b, e, vx, vy, w)
                 : velocities_disks<true, false>(p, m, f, rate, b, e, vx, vy, w);
  }
  if (lim)
    return typed ? velocities_range<false, true, true>(p, m, f, rate, b, e, vx, vy, w, *lim)
                 : velocities_range<false, false, true>(p, m, f, rate, b, e, vx, vy, w, *lim);
  return typed ? velocities_range<false, true>(p, m, f, rate, b, e, vx, vy, w)
               : velocities_range<false, false>(p, m, f, rate, b, e, vx, vy, w);
}

std::size_t disk_velocities(const Particles& p, const Mobility& m, const ForceField& f,
                            double rate, std::size_t b, std::size_t e, double* vx, double* vy,
                            const MoveLimits* lim) {
  const bool typed = m.species.on;
  if (lim)
    return typed ? velocities_disks<false, true, true>(p, m, f, rate, b, e, vx, vy, nullptr, *lim)
                 : velocities_disks<false, false, true>(p, m, f, rate, b, e, vx, vy, nullptr,
                                                        *lim);
  return typed ? velocities_disks<false, true>(p, m, f, rate, b, e, vx, vy, nullptr)
               : velocities_disks<false, false>(p, m, f, rate, b, e, vx, vy, nullptr);
}

std::size_t turn_angles(std::size_t n, double h, double w1, double w2, double* q,
                        const unsigned char* done) {
  return done != nullptr ? turn_constant<true>(n, h, w1, w2, q, done)
                         : turn_constant<false>(n, h, w1, w2, q, nullptr);
}

SHEARJAM_MULTIVERSION std::size_t apply_turns(std::size_t n, const double* turns, std::size_t k,
                                              double* __restrict q) {
  // piece by piece (4 KB, in L1), every turn in order over the piece
  constexpr std::size_t kPiece = 512;
  constexpr double kMax = std::numeric_limits<double>::max();
  std::size_t nonfinite = 0;
  for (std::size_t c = 0; c < n; c += kPiece) {
    double* __restrict r = q + c;
    const std::size_t m = std::min(kPiece, n - c);
    for (std::size_t j = 0; j < k; ++j) {
      const double t = turns[j];
      for (std::size_t i = 0; i < m; ++i) r[i] = r[i] + t;
    }
    for (std::size_t i = 0; i < m; ++i) nonfinite += !(std::abs(r[i]) <= kMax);
  }
  return nonfinite;
}

// (one pass: GCC would otherwise split the copy into q0 off as a memcpy and loop over q again)
SHEARJAM_MULTIVERSION __attribute__((optimize("no-tree-loop-distribute-patterns"))) void
predict_scaled(std::size_t n, double dt, double lambda, double* __restrict q,
               double* __restrict q0, const double* __restrict v) {
  for (std::size_t i = 0; i < n; ++i) {
    q0[i] = q[i];
    q[i] = lambda * (q[i] + dt * v[i]);
  }
}

SHEARJAM_MULTIVERSION std::size_t correct_scaled(std::size_t n, double h, double lambda,
                                                 double* __restrict q, const double* __restrict q0,
                                                 const double* __restrict v1,
                                                 const double* __restrict v2) {
  constexpr double kMax = std::numeric_limits<double>::max();
  std::size_t nonfinite = 0;
  for (std::size_t i = 0; i < n; ++i) {
    q[i] = lambda * q0[i] + h * (lambda * v1[i] + v2[i]);
    nonfinite += !(std::abs(q[i]) <= kMax);
  }
  return nonfinite;
}

SHEARJAM_MULTIVERSION void repredict_scaled(std::size_t n, double dt, double lambda,
                                            double* __restrict q, const double* __restrict q0,
                                            const double* __restrict v) {
  for (std::size_t i = 0; i < n; ++i) q[i] = lambda * (q0[i] + dt * v[i]);
}

SHEARJAM_MULTIVERSION std::size_t count_outside(std::size_t n, double Lx, double Ly,
                                                const double* __restrict x,
                                                const double* __restrict y) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < n; ++i)
    out += (y[i] < 0.0) | (y[i] >= Ly) | (x[i] < 0.0) | (x[i] >= Lx);
  return out;
}

} // namespace shearjam::detail
