// Validation 4: drag force, torque and force-moment tensor (Eq. 13, 14, 22) against direct
// Gauss-Legendre integration of the local drag Eq. 8 over the particle area; I and Delta I
// (Eq. 72-73) against integration of the moment-of-inertia tensor (Eq. 54).
#include <gtest/gtest.h>

#include "reference.hpp"
#include "shearjam/drag.hpp"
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
