// Validation 2: elastic force and torque equal minus the gradient of the pair energy, by
// central finite differences in x, y and theta of both particles, for all three contact types.
#include <gtest/gtest.h>

#include "shearjam/contact.hpp"
#include "shearjam/random.hpp"

using namespace shearjam;

namespace {

struct Pair {
  double xi, yi, thi, xj, yj, thj, ai, Ri, aj, Rj;
  double energy() const {
    return pair_force({xi - xj, yi - yj}, {std::cos(thi), std::sin(thi)}, ai, Ri,
                      {std::cos(thj), std::sin(thj)}, aj, Rj)
        .energy;
  }
  PairForce force() const {
    return pair_force({xi - xj, yi - yj}, {std::cos(thi), std::sin(thi)}, ai, Ri,
                      {std::cos(thj), std::sin(thj)}, aj, Rj);
  }
};

// Central difference with h = 1e-6: truncation ~h^2 U''' ~ 1e-12, round-off ~1e-16/h = 1e-10;
// forces here are ~1e-2, so a tolerance of 1e-8 absolute is four decades above both.
double fd(Pair p, double Pair::*var, double h = 1e-6) {
  Pair a = p, b = p;
  a.*var += h;
  b.*var -= h;
  return (a.energy() - b.energy()) / (2.0 * h);
}

void check_gradient(const Pair& p, ContactType expected) {
  const PairForce f = p.force();
  ASSERT_TRUE(f.contact);
  ASSERT_FALSE(f.crossed);
  ASSERT_EQ(f.type, expected);
  ASSERT_GT(f.energy, 1e-6);
  const double tol = 1e-8;
  EXPECT_NEAR(f.fx, -fd(p, &Pair::xi), tol);
  EXPECT_NEAR(f.fy, -fd(p, &Pair::yi), tol);
  EXPECT_NEAR(-f.fx, -fd(p, &Pair::xj), tol);
  EXPECT_NEAR(-f.fy, -fd(p, &Pair::yj), tol);
  EXPECT_NEAR(f.tau_i, -fd(p, &Pair::thi), tol);
  EXPECT_NEAR(f.tau_j, -fd(p, &Pair::thj), tol);
}

} // namespace

TEST(ContactForce, GradientTipSide) {
  check_gradient({0.3, 2.7, M_PI / 2 + 0.2, 0.0, 0.0, 0.1, 2.0, 0.5, 2.0, 0.7}, ContactType::TipSide);
}

TEST(ContactForce, GradientTipTip) {
  const double th = 1.0; // V shape opening away from j: both closest points are tips
  check_gradient({2.0 + 2.0 * std::cos(th) + 0.35, 2.0 * std::sin(th) + 0.1, th, 0, 0, 0.05, 2.0,
                  0.5, 2.0, 0.5},
                 ContactType::TipTip);
}

TEST(ContactForce, GradientSideSide) {
  check_gradient({1.5, 0.8, 0.03, 0.0, 0.0, 0.0, 2.0, 0.5, 2.0, 0.7}, ContactType::SideSide);
}

TEST(ContactForce, GradientDisks) {
  check_gradient({0.5, 0.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.7}, ContactType::TipTip);
}

TEST(ContactForce, RandomOverlapsAndNewtonThird) {
  // Random overlapping rod pairs: gradient check wherever the contact is not within h of a
  // change of the minimising tip (a kink of the min), and the torque balance about a common
  // origin: tau_i + tau_j + (r_i - r_j) x F_i = 0 (angular momentum conservation).
  Rng rng(5);
  int checked = 0;
  for (int k = 0; k < 2000 && checked < 200; ++k) {
    Pair p{4 * rng.uniform() - 2, 4 * rng.uniform() - 2, M_PI * rng.uniform(), 0, 0,
           M_PI * rng.uniform(), 1.5 * rng.uniform(), 0.5, 1.5 * rng.uniform(), 0.7};
    const PairForce f = p.force();
    if (!f.contact || f.crossed || f.energy < 1e-6) continue;
    const double ang = f.tau_i + f.tau_j + (p.xi - p.xj) * f.fy - (p.yi - p.yj) * f.fx;
    EXPECT_NEAR(ang, 0.0, 1e-14);
    // skip near-kinks: compare one-sided differences
    Pair a = p;
    a.thi += 1e-5;
    if (a.force().type != f.type) continue;
    EXPECT_NEAR(f.fx, -fd(p, &Pair::xi), 1e-7);
    EXPECT_NEAR(f.tau_i, -fd(p, &Pair::thi), 1e-7);
    ++checked;
  }
  EXPECT_GE(checked, 100);
}
