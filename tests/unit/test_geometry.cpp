// Validation 1: spine-spine distance and closest points against dense brute-force sampling;
// contact classification on hand-built configurations.
#include <gtest/gtest.h>

#include "reference.hpp"
#include "shearjam/geometry.hpp"
#include "shearjam/random.hpp"

using namespace shearjam;

namespace {

Vec2 dir(double th) { return {std::cos(th), std::sin(th)}; }

// The kernel's closest points must (a) lie on the spines, (b) be |P_i - P_j| = r apart, and
// (c) be no farther apart than any sampled pair; sampling with m intervals finds the minimum to
// within the Lipschitz bound (ai + aj) * 2/m (distance is 1-Lipschitz in each point).
void check_against_sampling(Vec2 d, double thi, double ai, double thj, double aj) {
  const Vec2 ui = dir(thi), uj = dir(thj);
  const SpineGeometry g = spine_distance(d, ui, ai, uj, aj);
  const int m = 2000;
  const double sampled = ref::sampled_spine_distance(d, ui, ai, uj, aj, m);
  const double r = std::sqrt(g.r2);
  ASSERT_LE(std::abs(g.s), ai + 1e-15);
  ASSERT_LE(std::abs(g.t), aj + 1e-15);
  if (!g.crossed) {
    const double pr = std::hypot(d.x + g.s * ui.x - g.t * uj.x, d.y + g.s * ui.y - g.t * uj.y);
    ASSERT_NEAR(pr, r, 1e-13);
  }
  ASSERT_LE(r, sampled + 1e-13);
  ASSERT_GE(r, sampled - (ai + aj) * 2.0 / m - 1e-13);
}

} // namespace

TEST(SpineDistance, RandomPairsMatchBruteForce) {
  Rng rng(11);
  for (int k = 0; k < 400; ++k) {
    const double ai = 2.0 * rng.uniform(), aj = 2.0 * rng.uniform();
    const Vec2 d{6.0 * (rng.uniform() - 0.5), 6.0 * (rng.uniform() - 0.5)};
    check_against_sampling(d, M_PI * rng.uniform(), ai, M_PI * rng.uniform(), aj);
  }
}

TEST(SpineDistance, Crossing) {
  const SpineGeometry g = spine_distance({0.1, 0.05}, dir(0.3), 1.0, dir(1.9), 1.0);
  EXPECT_TRUE(g.crossed);
  EXPECT_EQ(g.r2, 0.0);
  // Just not crossing: shifted past the tip of j.
  const SpineGeometry h = spine_distance({0.0, 1.2}, dir(0.0), 1.0, dir(M_PI / 2), 1.0);
  EXPECT_FALSE(h.crossed);
  EXPECT_NEAR(std::sqrt(h.r2), 0.2, 1e-15);
}

TEST(SpineDistance, ParallelCollinearTouchingDisk) {
  // parallel, offset along and across
  check_against_sampling({0.7, 0.3}, 0.0, 1.0, 0.0, 1.0);
  EXPECT_NEAR(std::sqrt(spine_distance({0.7, 0.3}, dir(0), 1.0, dir(0), 1.0).r2), 0.3, 1e-15);
  // parallel at an angle
  check_against_sampling({0.4, 0.9}, 0.8, 1.3, 0.8, 0.6);
  // collinear, separated end to end by 0.25
  const auto g = spine_distance({2.25, 0.0}, dir(0), 1.0, dir(0), 1.0);
  EXPECT_NEAR(std::sqrt(g.r2), 0.25, 1e-15);
  EXPECT_DOUBLE_EQ(g.s, -1.0);
  EXPECT_DOUBLE_EQ(g.t, 1.0);
  check_against_sampling({2.25, 0.0}, 0.0, 1.0, 0.0, 1.0);
  // tips exactly touching end to end (r = 0 counts as crossed: no normal)
  EXPECT_TRUE(spine_distance({2.0, 0.0}, dir(0), 1.0, dir(0), 1.0).crossed);
  // disks: centre distance
  const auto dk = spine_distance({0.6, -0.8}, dir(0.3), 0.0, dir(2.0), 0.0);
  EXPECT_NEAR(std::sqrt(dk.r2), 1.0, 1e-15);
  EXPECT_FALSE(dk.crossed);
  // one disk-like spine against a rod
  check_against_sampling({0.5, 0.7}, 0.0, 0.0, 0.2, 1.5);
}

TEST(ContactType, HandBuilt) {
  const double dij = 1.0; // two R = 0.5 particles
  {
    // lower tip of vertical i (at y = 0.8) against the side of horizontal j: T shape
    SpineGeometry g = spine_distance({0.3, 2.8}, dir(M_PI / 2), 2.0, dir(0), 2.0);
    ASSERT_LT(g.r2, dij * dij);
    EXPECT_EQ(classify_contact({0.3, 2.8}, dir(M_PI / 2), 2.0, dir(0), 2.0, dij, g),
              ContactType::TipSide);
  }
  {
    // collinear end to end, overlapping caps
    SpineGeometry g = spine_distance({4.6, 0.0}, dir(0), 2.0, dir(0), 2.0);
    EXPECT_EQ(classify_contact({4.6, 0.0}, dir(0), 2.0, dir(0), 2.0, dij, g), ContactType::TipTip);
  }
  {
    // V shape opening away from j: the lower tip of i sits 0.3 beyond the right tip of j and
    // each tip projects outside the other spine, so both closest points are tips.
    const Vec2 d{2.3 + 2.0 * std::cos(1.0), 2.0 * std::sin(1.0)};
    SpineGeometry g = spine_distance(d, dir(1.0), 2.0, dir(0), 2.0);
    ASSERT_NEAR(std::sqrt(g.r2), 0.3, 1e-14);
    EXPECT_EQ(classify_contact(d, dir(1.0), 2.0, dir(0), 2.0, dij, g), ContactType::TipTip);
    // Folded back over j instead (i pointing up-left), j's tip lies alongside i: tip-side.
    const Vec2 d2{2.3 + 2.0 * std::cos(2.0), 2.0 * std::sin(2.0)};
    SpineGeometry g2 = spine_distance(d2, dir(2.0), 2.0, dir(0), 2.0);
    EXPECT_EQ(classify_contact(d2, dir(2.0), 2.0, dir(0), 2.0, dij, g2), ContactType::TipSide);
  }
  {
    // side by side, offset along the axis and slightly tilted: min at one tip
    const Vec2 d{1.5, 0.8};
    SpineGeometry g = spine_distance(d, dir(0.02), 2.0, dir(0), 2.0);
    EXPECT_EQ(classify_contact(d, dir(0.02), 2.0, dir(0), 2.0, dij, g), ContactType::SideSide);
    EXPECT_NEAR(std::sqrt(g.r2), 0.8 - 2.0 * std::sin(0.02), 1e-14); // at the lower tip of i
  }
  {
    // exactly parallel, offset 1.5 along: contact at the midpoint of the overlap [-0.5, 2]
    const Vec2 d{1.5, 0.8};
    SpineGeometry g = spine_distance(d, dir(0), 2.0, dir(0), 2.0);
    EXPECT_EQ(classify_contact(d, dir(0), 2.0, dir(0), 2.0, dij, g), ContactType::SideSide);
    EXPECT_NEAR(g.t, 0.5 * (-0.5 + 2.0), 1e-14);
    EXPECT_NEAR(g.s, g.t - 1.5, 1e-14);
    EXPECT_NEAR(std::sqrt(g.r2), 0.8, 1e-14);
  }
  {
    // a short rod lying fully alongside a long one is side-side too
    const Vec2 d{0.2, 0.9};
    SpineGeometry g = spine_distance(d, dir(0.01), 0.5, dir(0), 3.0);
    EXPECT_EQ(classify_contact(d, dir(0.01), 0.5, dir(0), 3.0, dij, g), ContactType::SideSide);
  }
  {
    // disks are always tip-tip
    SpineGeometry g = spine_distance({0.5, 0.5}, dir(0), 0.0, dir(1), 0.0);
    EXPECT_EQ(classify_contact({0.5, 0.5}, dir(0), 0.0, dir(1), 0.0, dij, g), ContactType::TipTip);
  }
}
