// Line contacts (line_contacts.hpp): a zigzag of parallel rods pressed side by side, offset
// along their axes so that each even rod's overlaps with its neighbours are centred at
// different places, is in equilibrium only with the contact points free along the overlaps:
// the model's single (midpoint) contact points leave a torque on every even rod.
#include <gtest/gtest.h>

#include <cmath>

#include "shearjam/fire.hpp"
#include "shearjam/line_contacts.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/shape.hpp"

using namespace shearjam;

namespace {

// 24 rods (alpha = 4, R = 1/2, a = 2) along x, stacked 0.98 apart in y (overlap 2%), with axial
// offsets 0, d1, 0, d2 repeating (forces along y only; the antisymmetric virial, which no choice
// of contact points changes, sums to zero). An even rod's overlaps along its axis are
// [d1 - a, a] with the rod above and [d2 - a, a] or [-a, a + d2] with the one below.
struct Zigzag {
  Particles p = make_bidisperse(24, 4.0, 1.0);
  Box box = Box(12.0, 24 * 0.98, 0.0);
  NeighborList nl{0.3};
  ForceField f;
  ForceTotals tot;
  std::vector<ContactRecord> rec;
  explicit Zigzag(double d1 = 0.3, double d2 = 0.9) {
    const double off[4] = {0.0, d1, 0.0, d2};
    for (int k = 0; k < 24; ++k) {
      p.x[k] = 6.0 + off[k % 4];
      p.y[k] = (k + 0.5) * 0.98;
      p.theta[k] = 0.0;
    }
  }
  void evaluate() {
    nl.build(p, box, 0.0);
    f.resize(p.size());
    compute_forces(p, box, nl, f, tot, true, &rec);
  }
};

} // namespace

TEST(LineContacts, ZigzagIsInEquilibriumOnlyAsLines) {
  Zigzag s;
  s.evaluate();
  ASSERT_EQ(s.rec.size(), 24u);
  for (const auto& c : s.rec) ASSERT_EQ(c.type, ContactType::SideSide);
  // forces balance on every rod (to round-off); the midpoint contacts of an even rod sit
  // (d2 - d1)/2 = 0.3 apart: a torque 0.3 F
  double fmax = 0.0;
  for (int k = 0; k < 24; ++k) fmax = std::max(fmax, std::hypot(s.f.fx[k], s.f.fy[k]));
  EXPECT_LT(fmax, 1e-14);
  const double F = (1.0 - 0.98) / 1.0; // |F| = (1 - r/d)/d, k_e = 1, d = 1
  const double point = max_generalized_force(s.p, s.f);
  EXPECT_NEAR(point, F * 0.3 / std::sqrt(s.p.I[0]), 1e-12);
  // as lines, every torque balances: what is left is the forces' round-off
  const LineResidual r = line_contact_residual(s.p, s.f, s.rec);
  EXPECT_EQ(r.line_contacts, 24);
  EXPECT_LT(r.max_force, 1e-14);
}

// Not parallel (one rod turned by 1e-4) is not a line: its torques stay.
TEST(LineContacts, ATurnedRodIsNotALine) {
  Zigzag s;
  s.p.theta[5] = 1e-4;
  s.evaluate();
  const LineResidual r = line_contact_residual(s.p, s.f, s.rec);
  EXPECT_EQ(r.line_contacts, 22);
  EXPECT_GT(r.max_force, 1e-3);
}

// Offsets to both sides whose overlaps do not intersect leave no common contact point: the
// torque F (s_below - s_above) of an even rod is at least F in size, and no line equilibrium.
TEST(LineContacts, DisjointOverlapsLeaveATorque) {
  Zigzag s(2.5, -2.5); // an even rod's overlaps [0.5, 2] and [-2, -0.5]: no common point
  s.evaluate();
  ASSERT_EQ(s.rec.size(), 24u);
  const LineResidual r = line_contact_residual(s.p, s.f, s.rec);
  EXPECT_EQ(r.line_contacts, 24);
  EXPECT_GT(r.max_force, 0.5 * 0.02 / std::sqrt(s.p.I[0]));
}

// FIRE with line contacts stops at once on the zigzag; without, it has to turn the rods.
TEST(LineContacts, FireRecognisesTheLineEquilibrium) {
  Zigzag s;
  s.nl.build(s.p, s.box, 0.0);
  FireParams fp;
  fp.force_tol = 1e-12;
  fp.max_iterations = 2000;
  fp.line_contacts = true;
  const FireResult r = fire_minimize(s.p, s.box, s.nl, 0.0, s.f, fp);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LT(r.max_force, 1e-12);
  Zigzag t;
  t.nl.build(t.p, t.box, 0.0);
  fp.line_contacts = false;
  const FireResult q = fire_minimize(t.p, t.box, t.nl, 0.0, t.f, fp);
  EXPECT_GT(q.iterations, 0);
}
