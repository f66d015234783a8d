// The renumbering of large systems along rows (reorder.hpp): it permutes only within a species
// and keeps every particle's state with its tag; it brings neighbours close in memory; and it
// is invisible in the files written (GSD frames in tag order) and in the physics of a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <numeric>
#include <random>
#include <tuple>

#include "sheared_state.hpp"
#include "shearjam/gsd.hpp"
#include "shearjam/init.hpp"
#include "shearjam/reorder.hpp"

using namespace shearjam;

TEST(Renumber, PermutesWithinSpeciesAndBringsNeighboursClose) {
  System s = testing_support::sheared(4096, 1.0, 0.85, 1e-3, 20);
  Particles p = s.particles;
  const Particles before = p;
  const double cell = s.nlist.list_range(p);
  renumber(p, cell);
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
  // numbers particles at random (about N/6 apart for N/2 per species); along rows it is about
  // the particles of one row of a species (measured 686 -> 44 for these 4096).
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
  EXPECT_LT(g1, 0.25 * g0) << "random " << g0 << ", rows " << g1;
  // a second pass over an ordered set changes nothing
  Particles q = p;
  renumber(q, cell);
  EXPECT_EQ(q.tag, p.tag);
}

// GSD frames put each particle at its tag: the renumbered system writes the same frame.
TEST(Renumber, InvisibleInTheFrames) {
  System s = testing_support::sheared(512, 4.0, 0.88, 1e-3, 20);
  const GsdFrame f0 = make_frame(s.particles, s.box, 7, 0.1);
  Particles p = s.particles;
  renumber(p, s.nlist.list_range(p));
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
TEST(Renumber, RunsAgreeWithoutRenumbering) {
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
