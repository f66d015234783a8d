// Validation 5 and 6: an isolated particle under shear.
// 5: rotation rate -<dtheta/dt>/rate = sqrt(1 - e^2)/2 with e = dI/I, and theta(t) against the
//    closed form of dtheta/dt = -rate f(theta), f = (1 - e cos 2theta)/2 (Eq. 15):
//      tan theta = sqrt((1-e)/(1+e)) tan(C - rate t sqrt(1-e^2)/2)
//    (differentiate to check; the ratio (1+e)/(1-e) would give f = (1 + e cos 2theta)/2, i.e.
//    the fastest rotation along the flow, contrary to the paper). A disk rotates at -rate/2.
// 6: particles follow v = rate y x across the Lees-Edwards boundary; resetting the offset by
//    Lx/Ly = 1 changes no energy, force or stress.
#include <gtest/gtest.h>

#include "reference.hpp"
#include "sheared_state.hpp"
#include "shearjam/shape.hpp"

using namespace shearjam;

namespace {

Config single(double alpha) {
  Config c;
  c.system.N = 1;
  c.system.radius_ratio = 1.0;
  c.system.alpha = alpha;
  c.system.phi = 0.01;
  c.shear.rate = 1e-2;
  return c;
}

// Continuous closed-form angle with phase C chosen so that theta(0) = theta0.
double closed_form(double theta0, double e, double gamma) {
  const double k = std::sqrt((1 - e) / (1 + e));
  const double C = std::atan2(std::sin(theta0), k * std::cos(theta0)); // tan C = tan(theta0)/k
  const double ph = C - gamma * std::sqrt(1 - e * e) / 2;
  const double th = std::atan2(k * std::sin(ph), std::cos(ph)); // same quadrant as ph
  // unwrap onto the branch continuous with theta0 (theta - ph stays bounded by pi/2)
  return th + 2 * M_PI * std::round((ph - th) / (2 * M_PI));
}

} // namespace

class Isolated : public ::testing::TestWithParam<double> {};

TEST_P(Isolated, JefferyOrbitAndRotationRate) {
  const double alpha = GetParam();
  System s(single(alpha));
  const double e = sc_inertia_diff(0.5, alpha) / sc_inertia_sum(0.5, alpha);
  const double th0 = s.particles.theta[0], x0 = s.particles.x[0], y0 = s.particles.y[0];
  // Integrate one full half-turn period T (theta decreases by pi) and a bit more.
  const double period_strain = 2 * M_PI / std::sqrt(1 - e * e);
  const long steps = std::lround(1.3 * period_strain / (1e-2 * 0.02));
  double maxerr = 0.0;
  for (long k = 0; k < steps; ++k) {
    s.advance(nullptr);
    if (k % 500 == 0)
      maxerr = std::max(maxerr, std::abs(s.particles.theta[0] - closed_form(th0, e, s.strain())));
  }
  // Heun's global error at rate*dt = 2e-4 per step is ~(2e-4)^2 per unit strain: 1e-7 is ample.
  EXPECT_LT(maxerr, 1e-7);
  // Mean rotation rate over the orbit: -(theta(T) - theta(0)) / T = sqrt(1 - e^2)/2 exactly;
  // compare via the closed form at the end (tested above) evaluated at a full period.
  EXPECT_NEAR(-(closed_form(th0, e, period_strain) - th0) / period_strain, std::sqrt(1 - e * e) / 2, 1e-12);
  // The particle is advected with the host flow: y fixed, x moving at rate * y (mod L).
  EXPECT_NEAR(s.particles.y[0], y0, 1e-13);
  const double expect_x = std::fmod(x0 + s.strain() * y0, s.box.Lx);
  EXPECT_NEAR(std::remainder(s.particles.x[0] - expect_x, s.box.Lx), 0.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Alphas, Isolated, ::testing::Values(0.001, 0.5, 1.0, 4.0));

// Pure shear (G = diag(eps_dot, -eps_dot)): an isolated rod turns onto the extension axis as
//   dtheta/dt = -e eps_dot sin 2theta  =>  tan theta(t) = tan theta_0 exp(-2 e eps_dot t)
// (drag_general.hpp), never past it; its centre is carried affinely, x = x0 exp(eps_dot t),
// y = y0 exp(-eps_dot t), exactly in box units. A disk does not turn at all.
TEST_P(Isolated, PureShearTurnsOntoTheExtensionAxis) {
  const double alpha = GetParam(), rate = 1e-2;
  Config c = single(alpha);
  c.system.phi = 0.001; // a box large enough for Hencky strain 1.5
  c.shear.protocol = "pure";
  c.shear.strain = 1.5;
  c.shear.discard = 0.0;
  System s(c);
  const double e = sc_inertia_diff(0.5, alpha) / sc_inertia_sum(0.5, alpha);
  const double th0 = s.particles.theta[0], x0 = s.particles.x[0], y0 = s.particles.y[0];
  const long steps = std::lround(1.5 / (rate * 0.02));
  double maxerr = 0.0;
  for (long k = 0; k < steps; ++k) {
    s.advance(nullptr);
    const double h = s.strain(), q = std::exp(-e * h);
    // the closed form on the branch of theta0 (theta never crosses a multiple of pi/2)
    const double expect = std::round(th0 / M_PI) * M_PI +
                          std::atan(std::tan(th0 - std::round(th0 / M_PI) * M_PI) * q * q);
    maxerr = std::max(maxerr, std::abs(s.particles.theta[0] - expect));
  }
  // Heun's global error at eps_dot dt = 2e-4 per step is ~(2e-4)^2 per unit strain.
  EXPECT_LT(maxerr, 1e-7);
  const double h = s.strain();
  EXPECT_NEAR(h, 1.5, 1e-12);
  EXPECT_NEAR(s.particles.x[0], x0 * std::exp(h), 1e-9);
  EXPECT_NEAR(s.particles.y[0], y0 * std::exp(-h), 1e-9);
  EXPECT_NEAR(s.box.Lx * s.box.Ly, std::pow(s.heun.box_length_origin(), 2), 1e-9);
  // and it has turned: |theta| mod pi shrank by exp(-2 e h) in tangent
  if (alpha >= 0.5) {
    EXPECT_LT(std::abs(std::remainder(s.particles.theta[0], M_PI)),
              std::abs(std::remainder(th0, M_PI)));
  }
}

// Dilute disks under pure shear are the Newtonian fluid of simple shear at the same |D|: the
// host's strain rate acting on rigid disks gives p_xx - p_yy = -2 eta0 eps_dot with
// eta0 = sum_i pi R_i^4 / (8 Lx Ly) (the closed form test_oscillatory uses), so sigma = 2 eta0
// eps_dot, eta = sigma / eps_dot = 2 eta0, and theta_- = 0 (least compressive along x), to
// round-off since nothing touches.
TEST(Isolated, DiluteDisksUnderPureShearAreNewtonian) {
  Config c = single(0.0);
  c.system.N = 2;
  c.system.phi = 0.001;
  c.shear.protocol = "pure";
  c.shear.strain = 0.5;
  c.shear.discard = 0.0;
  System s(c);
  s.particles.x = {0.25 * s.box.Lx, 0.75 * s.box.Lx};
  s.particles.y = {0.25 * s.box.Ly, 0.75 * s.box.Ly};
  s.nlist.invalidate();
  Sample smp;
  for (int k = 0; k < 1000; ++k) s.advance(k == 700 ? &smp : nullptr);
  const double area = std::pow(s.heun.box_length_origin(), 2); // Lx Ly at every step
  double eta0 = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) eta0 += M_PI * std::pow(s.particles.R[i], 4);
  eta0 /= 8.0 * area;
  double pt[4];
  for (int k = 0; k < 4; ++k) pt[k] = smp.p_el[k] + smp.p_dis[k];
  EXPECT_EQ(smp.p_el[0], 0.0);
  const StressDerived d = derive_stress(pt, 1e-2);
  EXPECT_NEAR(d.eta, 2.0 * eta0, 1e-12 * eta0);
  EXPECT_NEAR(d.p, 0.0, 1e-15);
  EXPECT_EQ(d.theta_minus_deg, 0.0);
}

TEST(Isolated, DiskDoesNotTurnUnderPureShear) {
  Config c = single(0.0);
  c.shear.protocol = "pure";
  c.shear.strain = 0.5;
  c.shear.discard = 0.0;
  System s(c);
  const double th0 = s.particles.theta[0];
  Sample smp;
  for (int k = 0; k < 1000; ++k) s.advance(k == 500 ? &smp : nullptr);
  EXPECT_EQ(s.particles.theta[0], th0);
  EXPECT_EQ(smp.rotation_rate, 0.0);
}

TEST(Isolated, DiskRotatesAtExactlyHalfTheRate) {
  System s(single(0.0));
  Sample smp;
  const double th0 = s.particles.theta[0];
  for (int k = 0; k < 1000; ++k) s.advance(k == 500 ? &smp : nullptr);
  EXPECT_DOUBLE_EQ(smp.rotation_rate, 0.5);
  EXPECT_NEAR(s.particles.theta[0] - th0, -0.5 * s.strain(), 1e-12);
}

TEST(LeesEdwards, RelativeMotionAcrossTheBoundaryIsAffine) {
  // Two distant non-touching disks, one near the bottom edge, one near the top: the minimum
  // image separation must evolve as d(t) = d0 + dgamma d0_y x, i.e. the image of the top
  // particle moves with the host flow below the boundary.
  Config c = single(0.0);
  c.system.N = 2;
  c.system.phi = 0.001;
  System s(c);
  auto& p = s.particles;
  p.x[0] = 0.3 * s.box.Lx;
  p.y[0] = 1.2;
  p.x[1] = 0.35 * s.box.Lx;
  p.y[1] = s.box.Lx - 1.3; // 2.5 apart across the boundary: never in contact
  s.nlist.invalidate();
  double dx0 = p.x[0] - p.x[1], dy0 = p.y[0] - p.y[1];
  s.box.minimum_image(dx0, dy0);
  ASSERT_NEAR(dy0, 2.5, 1e-12); // the nearest image is across the boundary
  for (int k = 0; k < 20000; ++k) s.advance(nullptr); // strain 4: many offset resets
  s.box.gamma = lees_edwards_offset(s.strain());
  double dx = p.x[0] - p.x[1], dy = p.y[0] - p.y[1];
  s.box.minimum_image(dx, dy);
  double ex = dx0 + s.strain() * dy0, ey = dy0;
  ex -= std::round(ex / s.box.Lx) * s.box.Lx;
  EXPECT_NEAR(dy, ey, 1e-12);
  EXPECT_NEAR(dx, ex, 1e-9);
}

TEST(LeesEdwards, OffsetResetChangesNothing) {
  for (double alpha : {0.0, 1.0}) {
    System s = testing_support::sheared(128, alpha, 0.88, 1e-2, 400, 0.42);
    ForceField f1, f2;
    f1.resize(128);
    f2.resize(128);
    ForceTotals t1, t2;
    Box b1 = s.box, b2 = s.box;
    b1.gamma = 0.49;
    b2.gamma = 0.49 - 1.0; // the same lattice, offset reset by Lx/Ly
    NeighborList n1(0.5), n2(0.5);
    n1.build(s.particles, b1, 0.0);
    n2.build(s.particles, b2, 0.0);
    compute_forces(s.particles, b1, n1, f1, t1, true);
    compute_forces(s.particles, b2, n2, f2, t2, true);
    ASSERT_GT(t1.contacts, 0);
    EXPECT_EQ(t1.contacts, t2.contacts);
    EXPECT_NEAR(t1.energy, t2.energy, 1e-13 * t1.energy);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(t1.virial[k], t2.virial[k], 1e-12 * std::abs(t1.virial[0]));
    for (int i = 0; i < 128; ++i) {
      EXPECT_NEAR(f1.fx[i], f2.fx[i], 1e-13);
      EXPECT_NEAR(f1.tau[i], f2.tau[i], 1e-13);
    }
  }
}

// Oscillatory shear (flow.hpp): dtheta/dt = -rate(t) f(theta) is solved by the same closed form
// at the instantaneous strain gamma(t) = gamma0 sin(2 pi t / T), and the centre follows
// x(t) = x0 + gamma(t) y0; after a whole cycle the rod is back where it started. gamma0 = 2,
// T = 2000 t0: |rate| dt <= 1.3e-4 per step, Heun's error ~1e-8 per unit strain, so 2e-7 over
// a cycle and a half (6 units of strain travelled) is ample for theta. For x, Heun is the
// trapezoid rule on rate(t) y0: error (dt^2/12) |d rate/dt| y0 <= 3.3e-5 x 2.5e-5 x 22 = 2e-8
// (L = 22 here). A rate taken at the wrong stage (a first-order scheme) would be off by ~1e-3.
TEST_P(Isolated, OscillatoryShearFollowsTheClosedForm) {
  const double alpha = GetParam();
  System s(single(alpha));
  const double dt = 0.02, T = 2000.0;
  s.heun = Heun(dt, Flow{OscillatoryShear{2.0, T}}, s.particles);
  const double e = sc_inertia_diff(0.5, alpha) / sc_inertia_sum(0.5, alpha);
  const double th0 = s.particles.theta[0], x0 = s.particles.x[0], y0 = s.particles.y[0];
  const long per_cycle = std::lround(T / dt);
  double maxerr = 0.0, maxx = 0.0;
  for (long k = 0; k < 3 * per_cycle / 2; ++k) {
    s.advance(nullptr);
    if (k % 250 == 0) {
      maxerr = std::max(maxerr, std::abs(s.particles.theta[0] - closed_form(th0, e, s.strain())));
      double dx = s.particles.x[0] - (x0 + s.strain() * y0), dy = s.particles.y[0] - y0;
      s.box.minimum_image(dx, dy);
      maxx = std::max(maxx, std::hypot(dx, dy));
    }
    if (k + 1 == per_cycle) {
      EXPECT_NEAR(s.strain(), 0.0, 1e-12);
      EXPECT_NEAR(s.particles.theta[0], th0, 2e-7);
    }
  }
  EXPECT_LT(maxerr, 2e-7);
  EXPECT_LT(maxx, 3e-8);
  EXPECT_NEAR(s.heun.rate_at(0), 2.0 * 2 * M_PI / T, 1e-15);
}
