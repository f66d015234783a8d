// FIRE minimisation on hand-made cases: overlapping pairs of every contact type separate to
// zero energy; a minimised packing stays where it is; the residual is what FIRE reports and
// below its tolerance. And the compression flows' closed forms: the affine rescaling, and an
// isolated particle in the isotropically compressing host (r(t) = r0 L(t)/L0, theta fixed).
#include <gtest/gtest.h>

#include <random>

#include <cmath>

#include "shearjam/compression.hpp"
#include "shearjam/fire.hpp"
#include "shearjam/init.hpp"

using namespace shearjam;

namespace {

struct TwoBody {
  Particles p;
  Box box;
  TwoBody(double alpha, double x1, double y1, double th0, double th1) {
    p = make_bidisperse(2, alpha, 1.0);
    box.set_square(30.0);
    p.x = {10.0, 10.0 + x1};
    p.y = {10.0, 10.0 + y1};
    p.theta = {th0, th1};
  }
};

double energy_of(const Particles& p, const Box& box) {
  NeighborList nl(0.3);
  nl.build(p, box, 0.0);
  ForceField f;
  f.resize(p.size());
  ForceTotals t;
  compute_forces(p, box, nl, f, t, true);
  return t.energy;
}

} // namespace

// Overlaps of 10-40% (disk-disk, tip-tip, tip-side, side-side, crossed at an angle): FIRE
// ends with no contact at all, so the energy is exactly 0 and so is every force.
TEST(Fire, OverlappingPairsSeparate) {
  const TwoBody cases[] = {
      {0.0, 0.7, 0.2, 0.0, 0.0},    // disks
      {4.0, 4.6, 0.1, 0.0, 0.0},    // rods tip to tip
      {4.0, 2.2, 2.0, 0.0, 1.5708}, // tip of j on the side of i
      {4.0, 0.3, 0.8, 0.0, 0.0},    // parallel, side by side
      {4.0, 0.3, 0.8, 0.0, 0.3},    // side by side at an angle
      {1.0, 0.5, 0.6, 0.2, -0.4}};
  for (const auto& c0 : cases) {
    TwoBody c = c0;
    ASSERT_GT(energy_of(c.p, c.box), 1e-3);
    NeighborList nl(0.3);
    ForceField f;
    const FireResult r = fire_minimize(c.p, c.box, nl, 0.0, f);
    EXPECT_TRUE(r.converged);
    EXPECT_EQ(r.energy, 0.0);
    EXPECT_EQ(r.max_force, 0.0);
    EXPECT_EQ(r.totals.contacts, 0);
    EXPECT_LT(r.iterations, 1000);
    EXPECT_EQ(energy_of(c.p, c.box), 0.0);
  }
}

// A jammed disk packing (the quasistatic protocol, N = 64) is a minimum: minimising it again
// takes no iteration and moves nothing; its reported residual is the recomputed one, below
// force_tol; its energy lies in the window.
namespace {
struct Jammed {
  Particles p = make_bidisperse(64, 0.0, 1.4);
  Box box;
  JamConfig jc;
  NeighborList nl{0.2};
  FireParams fp;
  QuasistaticState st;
  JamOutcome o;
  Jammed() {
    jc.phi_init = 0.7;
    box.set_square(box_length_for(p, jc.phi_init));
    place_random(p, box, 3, kPlacementGap);
    fp.energy_floor = 1e-18;
    st.phi = jc.phi_init;
    st.dphi = jc.dphi;
    o = compress_quasistatic(p, box, nl, jc, fp, st, [](auto&&...) {});
  }
};
} // namespace

TEST(Fire, MinimumStaysPut) {
  Jammed j;
  Particles& p = j.p;
  Box& box = j.box;
  JamConfig& jc = j.jc;
  NeighborList& nl = j.nl;
  FireParams& fp = j.fp;
  QuasistaticState& st = j.st;
  ASSERT_EQ(j.o, JamOutcome::Jammed);
  EXPECT_TRUE(st.last_converged);
  EXPECT_GE(st.energy, jc.energy_low);
  EXPECT_LE(st.energy, jc.energy_high);
  EXPECT_LT(st.max_force, fp.force_tol);
  ForceField f;
  const Particles before = p;
  const FireResult r = fire_minimize(p, box, nl, 0.0, f, fp);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(p.x, before.x);
  EXPECT_EQ(p.y, before.y);
  EXPECT_DOUBLE_EQ(r.max_force, st.max_force);
  EXPECT_LT(max_generalized_force(p, f), fp.force_tol);
  EXPECT_NEAR(r.energy / 64.0, st.energy, 1e-30);
}

// An energy in the window counts as jammed only at mechanical equilibrium. The jammed packing
// above with every centre moved by up to 1e-9 (energy still in the window, forces far above
// force_tol) and max_iterations = 5: five rounds of 5 iterations cannot converge, and the
// verdict is Unconverged (before the rounds and this rule it was Jammed at once); with the
// default max_iterations the same start is jammed again, at equilibrium.
TEST(Compression, WindowCountsOnlyAtEquilibrium) {
  Jammed j;
  ASSERT_EQ(j.o, JamOutcome::Jammed);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1e-9, 1e-9);
  for (std::size_t i = 0; i < j.p.size(); ++i) {
    j.p.x[i] += u(rng);
    j.p.y[i] += u(rng);
  }
  j.nl.invalidate();
  const Particles start = j.p;
  QuasistaticState st = j.st;
  st.minimized = false;
  FireParams fp = j.fp;
  fp.max_iterations = 5;
  std::int64_t calls = 0;
  const JamOutcome o = compress_quasistatic(j.p, j.box, j.nl, j.jc, fp, st,
                                            [&](auto&&...) { ++calls; });
  EXPECT_EQ(o, JamOutcome::Unconverged);
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(st.last_converged);
  EXPECT_GE(st.energy, j.jc.energy_low);
  EXPECT_LE(st.energy, j.jc.energy_high);
  EXPECT_EQ(st.last_iterations, kMinimiseRounds * 5);
  EXPECT_GT(st.max_force, fp.force_tol);
  j.p = start;
  j.nl.invalidate();
  QuasistaticState st2 = j.st;
  st2.minimized = false;
  EXPECT_EQ(compress_quasistatic(j.p, j.box, j.nl, j.jc, j.fp, st2, [](auto&&...) {}),
            JamOutcome::Jammed);
  EXPECT_TRUE(st2.last_converged);
  EXPECT_LT(st2.max_force, j.fp.force_tol);
}

// A minimisation that cannot finish in max_iterations says so.
TEST(Fire, ReportsNotConverged) {
  TwoBody c(4.0, 0.3, 0.8, 0.0, 0.3);
  NeighborList nl(0.3);
  ForceField f;
  FireParams fp;
  fp.max_iterations = 3;
  const FireResult r = fire_minimize(c.p, c.box, nl, 0.0, f, fp);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_GT(r.max_force, fp.force_tol);
}

// rescale_to is affine: every centre keeps its position in box units (to round-off), the
// packing fraction is the one asked for.
TEST(Compression, RescaleIsAffine) {
  Particles p = make_bidisperse(32, 2.0, 1.4);
  Box box;
  box.set_square(box_length_for(p, 0.3));
  place_random(p, box, 1, kPlacementGap);
  const Particles q = p;
  const double L0 = box.Lx;
  NeighborList nl(0.3);
  rescale_to(p, box, nl, 0.6);
  EXPECT_NEAR(phi_of(p, box.Lx), 0.6, 1e-15);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p.x[i] / box.Lx, q.x[i] / L0, 1e-15);
    EXPECT_NEAR(p.y[i] / box.Lx, q.y[i] / L0, 1e-15);
    EXPECT_EQ(p.theta[i], q.theta[i]);
  }
}

// Closed form of the "rate" flow for particles that never touch: the host carries each centre
// affinely, r(n) = r0 L(n)/L0 with L(n) = L0 exp(-rate n dt), and exerts no torque. Heun's
// scaled-coordinate update is exact here (ds/dt = 0), so the agreement is to round-off (the
// product of ~2500 factors lambda against one exp: ~1e-13 relative); the run ends where phi
// would pass phi_stop = 0.01, long before the particles meet.
TEST(Compression, IsolatedParticlesFollowTheHost) {
  Particles p = make_bidisperse(2, 4.0, 1.0);
  Box box;
  box.set_square(400.0);
  p.x = {100.0, 300.0};
  p.y = {120.0, 310.0};
  p.theta = {0.4, -1.1};
  const Particles q = p;
  NeighborList nl(0.3);
  JamConfig jc;
  jc.rate = 0.05;
  const double dt = 0.02;
  const RateCompression rc = compress_at_rate(p, box, nl, jc, dt, nullptr, 0.01);
  EXPECT_FALSE(rc.reached);
  EXPECT_EQ(rc.pressure, 0.0);
  const double L = 400.0 * std::exp(-jc.rate * dt * static_cast<double>(rc.steps));
  EXPECT_NEAR(box.Lx, L, 1e-12 * L);
  EXPECT_NEAR(rc.phi, 0.01, 0.01 * 2 * jc.rate * dt);
  EXPECT_GT(rc.steps, 1000);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(p.x[i], q.x[i] * L / 400.0, 1e-12 * L);
    EXPECT_NEAR(p.y[i], q.y[i] * L / 400.0, 1e-12 * L);
    EXPECT_EQ(p.theta[i], q.theta[i]);
  }
}

// The residual FIRE converges on, max_i max(|F_i|, |tau_i| / sqrt(I_i)) (vectorised over eight
// running maxima), equals the plain maximum wherever the largest entry sits: in any of the
// eight lanes, in the tail past the last multiple of eight, as a force or as a torque.
TEST(Fire, MaxGeneralizedForceIsThePlainMaximum) {
  const std::size_t n = 1003; // 125 groups of eight and a tail of 3
  Particles p = make_bidisperse(n, 2.0, 1.4);
  ForceField f;
  f.resize(n);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) f.fx[i] = u(rng), f.fy[i] = u(rng), f.tau[i] = u(rng);
  auto plain = [&] {
    double m = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      m = std::max({m, std::hypot(f.fx[i], f.fy[i]), std::abs(f.tau[i]) / std::sqrt(p.I[i])});
    return m;
  };
  for (std::size_t at : {std::size_t{0}, std::size_t{5}, std::size_t{7}, std::size_t{500},
                         std::size_t{1000}, std::size_t{1002}})
    for (bool torque : {false, true}) {
      const double fx = f.fx[at], fy = f.fy[at], tau = f.tau[at];
      if (torque)
        f.tau[at] = 40.0 * std::sqrt(p.I[at]);
      else
        f.fx[at] = 40.0, f.fy[at] = 0.0;
      EXPECT_NEAR(max_generalized_force(p, f), 40.0, 1e-12) << at << " " << torque;
      EXPECT_NEAR(max_generalized_force(p, f), plain(), 1e-12) << at << " " << torque;
      f.fx[at] = fx, f.fy[at] = fy, f.tau[at] = tau;
    }
  EXPECT_NEAR(max_generalized_force(p, f), plain(), 1e-12);
}
