// The list's validity count of disks compares squared displacements with sqrt_bound(thresh)
// instead of taking square roots: it must decide exactly as sqrt(d^2) < thresh, for every d^2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "sheared_state.hpp"
#include "shearjam/neighbor_list.hpp"

using namespace shearjam;

namespace {

std::uint64_t mix(std::uint64_t& z) { // splitmix64
  z += 0x9e3779b97f4a7c15ull;
  std::uint64_t r = z;
  r = (r ^ (r >> 30)) * 0xbf58476d1ce4e5b9ull;
  r = (r ^ (r >> 27)) * 0x94d049bb133111ebull;
  return r ^ (r >> 31);
}
double uniform(std::uint64_t& z) { return static_cast<double>(mix(z) >> 11) * 0x1.0p-53; }

} // namespace

TEST(ListCount, SquareRootBoundIsExact) {
  std::uint64_t z = 7;
  int disagreements = 0, checked = 0;
  const double special[] = {0.1, 0.15, 0.05, 1.0, 2.0, 1e-300, 5e-324, 1e150};
  for (int k = 0; k < 3000; ++k) {
    const double t = k < 8 ? special[k] : std::exp(std::log(1e-4) + uniform(z) * std::log(2e4));
    const double q = sqrt_bound(t);
    ASSERT_TRUE(std::sqrt(q) >= t) << t;
    ASSERT_TRUE(q == 0.0 || std::sqrt(std::nextafter(q, 0.0)) < t) << t; // the smallest
    // every double within 40 of the bound, and random ones around t^2
    double d2 = q;
    for (int s = 0; s < 40; ++s) d2 = std::nextafter(d2, 0.0);
    for (int s = 0; s < 80; ++s, d2 = std::nextafter(d2, 1e308)) {
      disagreements += (std::sqrt(d2) < t) != (d2 < q);
      ++checked;
    }
    for (int s = 0; s < 20; ++s) {
      const double r = t * t * (0.99 + 0.02 * uniform(z));
      disagreements += (std::sqrt(r) < t) != (r < q);
      ++checked;
    }
  }
  EXPECT_EQ(disagreements, 0) << "of " << checked;
  // no positive threshold: every particle counts, as sqrt(d^2) < t never holds
  for (double t : {0.0, -0.0, -1.0}) EXPECT_EQ(sqrt_bound(t), 0.0);
  EXPECT_FALSE(std::numeric_limits<double>::quiet_NaN() < sqrt_bound(0.1)); // NaN counts
}

// The disks' count (MoveTest::disks) equals the square-root formula particle range by
// particle range, with displacements spread around the threshold, sheared and scaled boxes.
TEST(ListCount, DisksCountAsTheSquareRootDoes) {
  System s = testing_support::sheared(1024, 0.0, 0.84, 2e-3, 20);
  std::uint64_t z = 99;
  for (int scaled = 0; scaled < 2; ++scaled) {
    Box box = s.box;
    double g = s.heun.box_strain_at(s.step);
    s.nlist = NeighborList(s.nlist.skin(), default_margin(0.0)); // (its first build: two levels)
    s.nlist.build(s.particles, box, g);
    Particles p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += 0.12 * (2.0 * uniform(z) - 1.0);
      p.y[i] += 0.12 * (2.0 * uniform(z) - 1.0);
    }
    if (scaled) box.Lx *= 1.0 - 1e-4, box.Ly *= 1.0 - 1e-4; // the scaled test
    else g += 1e-3;                                          // the sheared test, dg != 0
    NeighborList::MoveTest t = s.nlist.move_test(p, box, g);
    ASSERT_TRUE(t.ok);
    t.disks = true;
    const NeighborList::State ref = s.nlist.state();
    // two levels (System's list): the active pairs were filtered at the build, from the same
    // positions, so their count is the same formula with the margin's threshold
    ASSERT_TRUE(t.active);
    // just built: the candidates' count is 0 whenever the active one is (sheared box only)
    EXPECT_EQ(t.candidates_pass, scaled == 0);
    NeighborList::MoveTest fused = t, alone = t; // both counts, the active count alone
    fused.candidates_pass = false;
    alone.candidates_pass = true;
    std::int64_t total = 0, total_a = 0;
    for (std::size_t b = 0; b < p.size(); b += 100) {
      const std::size_t e = std::min(p.size(), b + 100);
      std::int64_t expect = 0, expect_a = 0;
      for (std::size_t i = b; i < e; ++i) {
        const double dx = p.x[i] - t.lx * ref.xr[i] - t.dg * ref.yr[i];
        const double dy = p.y[i] - t.ly * ref.yr[i];
        expect += !(std::sqrt(dx * dx + dy * dy) < t.thresh);
        const double ex = p.x[i] - t.a_lx * ref.xr[i] - t.a_dg * ref.yr[i];
        const double ey = p.y[i] - t.a_ly * ref.yr[i];
        expect_a += !(std::sqrt(ex * ex + ey * ey) < t.a_thresh);
      }
      EXPECT_EQ(s.nlist.count_moved(fused, p, b, e),
                expect * NeighborList::kCandidateUnit + expect_a)
          << b;
      EXPECT_EQ(s.nlist.count_moved(alone, p, b, e), expect_a) << b;
      total += expect;
      total_a += expect_a;
    }
    EXPECT_GT(total, 50) << scaled;
    EXPECT_LT(total, static_cast<std::int64_t>(p.size()) - 50) << scaled;
    EXPECT_GT(total_a, total) << scaled; // the margin's threshold is lower
  }
}
