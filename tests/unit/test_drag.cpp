// Validation 4: drag force, torque and force-moment tensor (Eq. 13, 14, 22) against direct
// Gauss-Legendre integration of the local drag Eq. 8 over the particle area; I and Delta I
// (Eq. 72-73) against integration of the moment-of-inertia tensor (Eq. 54).
#include <gtest/gtest.h>

#include "reference.hpp"
#include "shearjam/drag.hpp"
#include "shearjam/drag_general.hpp"

#include <cmath>
#include <utility>
#include "shearjam/shape.hpp"

using namespace shearjam;

namespace {

struct Integrated {
  double area = 0, Ixx = 0, Iyy = 0, Ixy = 0; // per unit area after normalisation
  double F[2] = {0, 0}, tau = 0, Sigma[4] = {0, 0, 0, 0};
};

// The integrands are polynomials of degree <= 2 in the body coordinates, and smooth in the cap
// angle, so 24 Gauss points per dimension reproduce them to round-off.
Integrated integrate(double R, double alpha, double theta, double xc, double yc, double vx,
                     double vy, double omega, double rate) {
  Integrated out;
  ref::integrate_area(R, alpha * R, theta, 24, [&](double dx, double dy, double w) {
    out.area += w;
    out.Ixx += w * dy * dy;
    out.Iyy += w * dx * dx;
    out.Ixy -= w * dx * dy;
    // Eq. 8-9, 12: f = -k_d [v + omega z x dr - rate y x]
    const double fx = -(vx - omega * dy - rate * (yc + dy));
    const double fy = -(vy + omega * dx);
    out.F[0] += w * fx;
    out.F[1] += w * fy;
    out.tau += w * (dx * fy - dy * fx);
    out.Sigma[0] += w * dx * fx;
    out.Sigma[1] += w * dx * fy;
    out.Sigma[2] += w * dy * fx;
    out.Sigma[3] += w * dy * fy;
  });
  (void)xc;
  out.Ixx /= out.area;
  out.Iyy /= out.area;
  out.Ixy /= out.area;
  return out;
}

} // namespace

class DragVsIntegration : public ::testing::TestWithParam<double> {};

TEST_P(DragVsIntegration, AllTerms) {
  const double alpha = GetParam();
  for (double R : {0.5, 0.7})
    for (double theta : {0.0, 0.4, 1.3, 2.9, -0.7}) {
      const double xc = 3.1, yc = -1.7, vx = 0.013, vy = -0.02, om = 0.037, rate = 0.05;
      const Integrated q = integrate(R, alpha, theta, xc, yc, vx, vy, om, rate);
      const double A = sc_area(R, alpha), I = sc_inertia_sum(R, alpha), dI = sc_inertia_diff(R, alpha);
      const double tol = 1e-12;
      EXPECT_NEAR(q.area, A, tol * A);
      // eigenvalues of the integrated inertia tensor
      const double tr = q.Ixx + q.Iyy;
      const double diff = std::sqrt((q.Ixx - q.Iyy) * (q.Ixx - q.Iyy) + 4 * q.Ixy * q.Ixy);
      EXPECT_NEAR(tr, I, tol * I);
      EXPECT_NEAR(diff, dI, tol * I);
      double fx, fy;
      drag_force(vx, vy, yc, rate, A, fx, fy);
      EXPECT_NEAR(fx, q.F[0], tol);
      EXPECT_NEAR(fy, q.F[1], tol);
      EXPECT_NEAR(drag_torque(om, theta, rate, A, I, dI), q.tau, tol);
      double S[4];
      drag_moment(om, theta, rate, A, I, dI, S);
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(S[k], q.Sigma[k], tol) << "component " << k;
      // Eq. 23: torque is the antisymmetric part of the moment tensor
      EXPECT_NEAR(S[1] - S[2], drag_torque(om, theta, rate, A, I, dI), tol);
    }
}

INSTANTIATE_TEST_SUITE_P(Alphas, DragVsIntegration, ::testing::Values(0.0, 0.001, 0.25, 1.0, 4.0));

TEST(Shape, DiskLimits) {
  EXPECT_DOUBLE_EQ(sc_inertia_sum(0.5, 0.0), 0.125); // R^2 / 2
  EXPECT_DOUBLE_EQ(sc_inertia_diff(0.5, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(drag_f(1.234, 0.125, 0.0), 0.5);
}

// Drag for a general velocity gradient (drag_general.hpp) against Gauss-Legendre integration of
// Eq. 8 with u_host = G r, for simple shear, pure shear, isotropic compression and an arbitrary
// G; and equal, to round-off, to the simple-shear formulas the engine uses (drag.hpp).
TEST(DragGeneral, AgainstIntegrationForEveryFlow) {
  const VelocityGradient flows[] = {VelocityGradient::simple_shear(0.05),
                                    VelocityGradient::pure_shear(0.03),
                                    VelocityGradient::compression(0.02),
                                    {0.011, -0.037, 0.023, 0.004}};
  for (const auto& G : flows)
    for (double alpha : {0.0, 0.25, 1.0, 4.0})
      for (double theta : {0.0, 0.4, 1.3, -0.7}) {
        const double R = 0.7, xc = 3.1, yc = -1.7, vx = 0.013, vy = -0.02, om = 0.037;
        double F[2] = {0, 0}, tau = 0, S[4] = {0, 0, 0, 0};
        ref::integrate_area(R, alpha * R, theta, 24, [&](double dx, double dy, double w) {
          const double x = xc + dx, y = yc + dy;
          const double fx = -(vx - om * dy - (G.xx * x + G.xy * y));
          const double fy = -(vy + om * dx - (G.yx * x + G.yy * y));
          F[0] += w * fx;
          F[1] += w * fy;
          tau += w * (dx * fy - dy * fx);
          S[0] += w * dx * fx;
          S[1] += w * dx * fy;
          S[2] += w * dy * fx;
          S[3] += w * dy * fy;
        });
        const double A = sc_area(R, alpha), I = sc_inertia_sum(R, alpha), dI = sc_inertia_diff(R, alpha);
        // integrands are polynomials of degree <= 2 (smooth in the cap angle): round-off only;
        // the largest terms are ~A |G| L ~ 1, so 1e-12 absolute is four decades above it
        const double tol = 1e-12;
        double fx, fy;
        drag_force(G, vx, vy, xc, yc, A, fx, fy);
        EXPECT_NEAR(fx, F[0], tol);
        EXPECT_NEAR(fy, F[1], tol);
        EXPECT_NEAR(drag_torque(G, om, theta, A, I, dI), tau, tol);
        double M[4];
        drag_moment(G, om, theta, A, I, dI, M);
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(M[k], S[k], tol) << "component " << k;
      }
  // simple shear: the general formulas are the engine's Eq. 13-15, 22
  const double rate = 0.05, A = 2.3, I = 1.1, dI = 0.7, om = -0.02, th = 0.9;
  const auto G = VelocityGradient::simple_shear(rate);
  EXPECT_NEAR(drag_torque(G, om, th, A, I, dI), drag_torque(om, th, rate, A, I, dI), 1e-15);
  EXPECT_NEAR(host_rotation(G, th, dI / I), -rate * drag_f(th, I, dI), 1e-15);
  double a[4], b[4];
  drag_moment(G, om, th, A, I, dI, a);
  drag_moment(om, th, rate, A, I, dI, b);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a[k], b[k], 1e-15);
}

// Closed forms of an isolated rod: in pure shear tan theta(t) = tan theta_0 exp(-2 e rate t),
// the rod turns onto the extension axis x; in isotropic compression it does not turn. RK4 with
// 2000 steps over rate t = 3 (error ~ (h e rate)^4 per step, far below 1e-10).
TEST(DragGeneral, IsolatedRodInPureShearAlignsWithExtension) {
  const double R = 0.5, alpha = 4.0, e = sc_inertia_diff(R, alpha) / sc_inertia_sum(R, alpha);
  const double rate = 0.01, T = 300.0, th0 = 1.2;
  for (const auto& [G, pure] : {std::pair{VelocityGradient::pure_shear(rate), true},
                                std::pair{VelocityGradient::compression(rate), false}}) {
    double th = th0;
    const int n = 2000;
    const double h = T / n;
    auto w = [&](double t) { return host_rotation(G, t, e); };
    for (int k = 0; k < n; ++k) {
      const double k1 = w(th), k2 = w(th + 0.5 * h * k1), k3 = w(th + 0.5 * h * k2), k4 = w(th + h * k3);
      th += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const double expect = pure ? std::atan(std::tan(th0) * std::exp(-2.0 * e * rate * T)) : th0;
    EXPECT_NEAR(th, expect, 1e-10);
    if (pure) {
      EXPECT_LT(std::abs(th), 0.05); // on the extension axis after rate t = 3
    }
  }
}
