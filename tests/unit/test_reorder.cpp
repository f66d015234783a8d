// The Hilbert renumbering of large systems (reorder.hpp): the curve visits every cell once,
// each step to an edge neighbour; a renumbering permutes only within a species and keeps
// every particle's state with its tag; it brings neighbours close in memory; and it is
// invisible in the files written (GSD frames in tag order).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <numeric>
#include <random>
#include <tuple>

#include "sheared_state.hpp"
#include "shearjam/gsd.hpp"
#include "shearjam/reorder.hpp"

using namespace shearjam;

TEST(Hilbert, VisitsEveryCellOnceThroughEdgeNeighbours) {
  for (unsigned bits = 0; bits <= 6; ++bits) {
    const std::uint32_t n = 1u << bits;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> at(static_cast<std::size_t>(n) * n,
                                                            {n, n});
    for (std::uint32_t x = 0; x < n; ++x)
      for (std::uint32_t y = 0; y < n; ++y) {
        const std::uint64_t d = hilbert_index(bits, x, y);
        ASSERT_LT(d, at.size());
        ASSERT_EQ(at[d].first, n) << "cell index " << d << " twice";
        at[d] = {x, y};
      }
    for (std::size_t d = 1; d < at.size(); ++d) {
      const int dx = static_cast<int>(at[d].first) - static_cast<int>(at[d - 1].first);
      const int dy = static_cast<int>(at[d].second) - static_cast<int>(at[d - 1].second);
      EXPECT_EQ(std::abs(dx) + std::abs(dy), 1) << "bits " << bits << " step " << d;
    }
  }
}

TEST(OrderAlongCurve, PermutesWithinSpeciesAndBringsNeighboursClose) {
  System s = testing_support::sheared(4096, 1.0, 0.85, 1e-3, 20);
  Particles p = s.particles;
  const Particles before = p;
  const double cell = s.nlist.list_range(p);
  order_along_curve(p, cell, s.box.L);
  ASSERT_EQ(p.tag.size(), p.size());
  // each particle's state travels with its tag; the constants stay in place
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto t = static_cast<std::size_t>(p.tag[k]);
    EXPECT_EQ(p.x[k], before.x[t]);
    EXPECT_EQ(p.y[k], before.y[t]);
    EXPECT_EQ(p.theta[k], before.theta[t]);
    EXPECT_EQ(p.type[k], before.type[t]); // within the species
  }
  EXPECT_EQ(p.R, before.R);
  EXPECT_EQ(p.a, before.a);
  std::vector<std::int32_t> sorted = p.tag;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], static_cast<std::int32_t>(k));
  // Locality: the mean index distance of listed pairs within one species. The random start
  // numbers particles at random (about N/6 apart for N/2 per species); along the curve it is
  // ~N^(1/2) (measured 686 -> 62 for these 4096).
  auto mean_gap = [&](const Particles& q) {
    NeighborList nl(0.3);
    nl.build(q, s.box, s.strain());
    double sum = 0.0;
    std::size_t m = 0;
    for (std::size_t k = 0; k < nl.pairs(); ++k) {
      const auto i = nl.first()[k], j = nl.nbr()[k];
      if (q.type[static_cast<std::size_t>(i)] != q.type[static_cast<std::size_t>(j)]) continue;
      sum += std::abs(j - i);
      ++m;
    }
    return sum / static_cast<double>(m);
  };
  const double g0 = mean_gap(before), g1 = mean_gap(p);
  EXPECT_GT(g0, 400.0);
  EXPECT_LT(g1, 0.25 * g0) << "random " << g0 << ", curve " << g1;
  // a second pass over an ordered set changes nothing
  Particles q = p;
  order_along_curve(q, cell, s.box.L);
  EXPECT_EQ(q.tag, p.tag);
}

// GSD frames put each particle at its tag: the renumbered system writes the same frame.
TEST(OrderAlongCurve, InvisibleInTheFrames) {
  System s = testing_support::sheared(512, 4.0, 0.88, 1e-3, 20);
  const GsdFrame f0 = make_frame(s.particles, s.box, 7, 0.1);
  Particles p = s.particles;
  order_along_curve(p, s.nlist.list_range(p), s.box.L);
  ASSERT_NE(p.x, s.particles.x); // really renumbered
  const GsdFrame f1 = make_frame(p, s.box, 7, 0.1);
  EXPECT_EQ(f1.x, f0.x);
  EXPECT_EQ(f1.y, f0.y);
  EXPECT_EQ(f1.theta, f0.theta);
  EXPECT_EQ(f1.type, f0.type);
}

// Whole runs with and without renumbering are the same physics: the final frames agree to
// round-off grown over the run (the force sums are taken in another order), here 1e-9 after
// 3000 steps of a dense rod system with several renumberings.
TEST(OrderAlongCurve, RunsAgreeWithoutRenumbering) {
  System a = testing_support::sheared(512, 4.0, 0.88, 1e-3, 0);
  System b = testing_support::sheared(512, 4.0, 0.88, 1e-3, 0);
  b.reorder_min = 0;
  for (int k = 0; k < 3000; ++k) {
    a.advance(nullptr);
    b.advance(nullptr);
  }
  ASSERT_FALSE(b.particles.tag.empty());
  EXPECT_TRUE(a.particles.tag.empty()); // 512 < kReorderMin
  EXPECT_GE(b.nlist.builds(), 2 * kReorderEvery);
  const GsdFrame fa = make_frame(a.particles, a.box, 0, 0.0), fb = make_frame(b.particles, b.box, 0, 0.0);
  for (std::size_t i = 0; i < fa.x.size(); ++i) {
    EXPECT_NEAR(fb.x[i], fa.x[i], 1e-9) << i;
    EXPECT_NEAR(fb.y[i], fa.y[i], 1e-9) << i;
    EXPECT_NEAR(fb.theta[i], fa.theta[i], 1e-9) << i;
  }
}
