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
  for (std::size_t k = 0; k < sorted.size(); ++k)
    ASSERT_EQ(sorted[k], static_cast<std::int32_t>(k));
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
  const GsdFrame fa = make_frame(a.particles, a.box, 0, 0.0),
                 fb = make_frame(b.particles, b.box, 0, 0.0);
  for (std::size_t i = 0; i < fa.x.size(); ++i) {
    EXPECT_NEAR(fb.x[i], fa.x[i], 1e-9) << i;
    EXPECT_NEAR(fb.y[i], fa.y[i], 1e-9) << i;
    EXPECT_NEAR(fb.theta[i], fa.theta[i], 1e-9) << i;
  }
}

// The block order (reorder.hpp): each species cut into tiles of `tile` particles, bands of C
// tiles by y, tiles by x within a band, rows within a tile; C the largest divisor of the tile
// count not above half of it; fewer than four tiles are the rows order itself (tile = 400: one
// tile, whose rows order the loop checks; order_by_rows is this case by construction).
TEST(OrderByBlocks, BandsOfTilesOfRows) {
  EXPECT_EQ(block_columns(1), 1u);
  EXPECT_EQ(block_columns(2), 1u);
  EXPECT_EQ(block_columns(3), 1u);
  EXPECT_EQ(block_columns(4), 2u);
  EXPECT_EQ(block_columns(7), 1u);
  EXPECT_EQ(block_columns(8), 4u);
  EXPECT_EQ(block_columns(9), 3u);
  EXPECT_EQ(block_columns(32), 16u);
  Particles p = make_bidisperse(800, 2.0, 1.4); // two species of 400
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 40.0);
  for (std::size_t i = 0; i < p.size(); ++i) p.x[i] = u(rng), p.y[i] = u(rng), p.theta[i] = u(rng);
  const double h = 3.7;
  for (const std::size_t tile : {50, 25, 40, 130, 400}) { // 8, 16, 10, 4 and 1 tiles
    SCOPED_TRACE(tile);
    Particles q = p;
    q.tag.resize(q.size());
    std::iota(q.tag.begin(), q.tag.end(), 0);
    order_by_blocks(q, h, tile);
    for (std::size_t i = 0; i < q.size(); ++i) { // each state travels with its tag
      const auto t = static_cast<std::size_t>(q.tag[i]);
      ASSERT_EQ(q.x[i], p.x[t]);
      ASSERT_EQ(q.y[i], p.y[t]);
      ASSERT_EQ(q.theta[i], p.theta[t]);
      ASSERT_EQ(q.type[i], p.type[t]);
    }
    EXPECT_EQ(q.R, p.R);
    EXPECT_EQ(q.a, p.a);
    const std::size_t k = (400 + tile - 1) / tile, c = block_columns(k);
    for (std::size_t b : {std::size_t{0}, std::size_t{400}}) {
      std::vector<std::tuple<double, double, double>> was, now;
      for (std::size_t i = b; i < b + 400; ++i) {
        was.emplace_back(p.x[i], p.y[i], p.theta[i]);
        now.emplace_back(q.x[i], q.y[i], q.theta[i]);
      }
      std::sort(was.begin(), was.end());
      std::sort(now.begin(), now.end());
      EXPECT_EQ(was, now) << "species at " << b; // a permutation within the species
      auto tile_of = [&](std::size_t i) { return (i - b) / tile; };
      for (std::size_t i = b; i < b + 400; ++i)
        for (std::size_t j = i + 1; j < b + 400; ++j) {
          const std::size_t ti = tile_of(i), tj = tile_of(j);
          if (c > 1 && ti / c < tj / c) { // bands by y
            ASSERT_LE(q.y[i], q.y[j]) << i << " " << j;
          }
          if (c > 1 && ti / c == tj / c && ti < tj) { // tiles by x within a band
            ASSERT_LE(q.x[i], q.x[j]) << i << " " << j;
          }
          if (ti == tj && j == i + 1) { // rows within a tile
            const double ri = std::floor(q.y[i] / h), rj = std::floor(q.y[j] / h);
            ASSERT_TRUE(ri < rj || (ri == rj && q.x[i] <= q.x[j])) << i;
          }
        }
    }
  }
}
