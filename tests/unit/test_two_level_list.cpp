// The neighbour list's two levels (NeighborList, margin > 0): the forces read only the active
// pairs, the candidates within d_ij + margin at their last filtering. Checked here:
// - whole runs give the same bits as with one level (positions, angles, rebuilds, samples), on
//   one thread (serial and by blocks) and two, sheared and pure-sheared, disks and rods, with
//   many filterings inside the run;
// - the active pairs are exactly the candidates within the margin, against the spine distance
//   of the O(N^2) reference (tests/reference.hpp), at a build and after a filtering;
// - no contact is ever outside the active pairs: at every step, every touching pair of the
//   all-images reference is an active pair of the list the next evaluation reads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <tuple>
#include <utility>

#include "reference.hpp"
#include "same_state.hpp"
#include "sheared_state.hpp"
#include "shearjam/species.hpp"

using namespace shearjam;

namespace {

struct Outcome {
  Doubles x, y, theta;
  std::uint64_t builds = 0, refilters = 0;
  std::vector<Sample> samples;
};

// 400 steps (a sample every 100th) of variant v (sheared_state.hpp: disks, rods alpha = 4,
// alpha = 0.01, pure shear of alpha = 1; 9000 particles) with the list's margin (0: one level).
Outcome run(int variant, double margin, int threads, std::size_t block = 0) {
  System s = testing_support::step_variant(variant, 1e-3);
  for (int k = 0; k < 600; ++k) s.advance(nullptr); // past the random start's fastest motion
  s.nlist = NeighborList(s.nlist.skin(), margin);   // unbuilt: the first step builds
  s.set_threads(threads);
  if (block > 0) s.heun.set_blocks(0, block);
  Outcome o;
  o.samples = testing_support::advance_sampled(s, 400, 100);
  o.x = s.particles.x, o.y = s.particles.y, o.theta = s.particles.theta;
  o.builds = s.nlist.builds();
  o.refilters = s.nlist.refilters();
  return o;
}

// Distance from point (px, py) to the segment a-b.
double point_segment(double px, double py, double ax, double ay, double bx, double by) {
  const double ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
  const double t = l2 > 0.0 ? std::clamp(((px - ax) * ex + (py - ay) * ey) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(px - ax - t * ex, py - ay - t * ey);
}

// The spine distance of i and j (nearest image) minus R_i + R_j, in closed form independent of
// geometry.hpp: two segments in the plane that do not cross are closest at an end of one of
// them, so the distance is the least of the four end-to-segment distances (0 if they cross).
double gap(const Particles& p, const Box& box, int i, int j) {
  const ref::Vec2 d = ref::image_separation(p, box, i, j); // r_i - r_j
  const double uix = p.a[i] * std::cos(p.theta[i]), uiy = p.a[i] * std::sin(p.theta[i]);
  const double ujx = p.a[j] * std::cos(p.theta[j]), ujy = p.a[j] * std::sin(p.theta[j]);
  const double ax = d.x - uix, ay = d.y - uiy, bx = d.x + uix, by = d.y + uiy; // spine i
  const double cx = -ujx, cy = -ujy, ex = ujx, ey = ujy;                       // spine j at 0
  auto side = [](double ox, double oy, double px, double py, double qx, double qy) {
    return (px - ox) * (qy - oy) - (py - oy) * (qx - ox);
  };
  const bool cross = side(ax, ay, bx, by, cx, cy) * side(ax, ay, bx, by, ex, ey) < 0.0 &&
                     side(cx, cy, ex, ey, ax, ay) * side(cx, cy, ex, ey, bx, by) < 0.0;
  const double r =
      cross ? 0.0
            : std::min(
                  {point_segment(ax, ay, cx, cy, ex, ey), point_segment(bx, by, cx, cy, ex, ey),
                   point_segment(cx, cy, ax, ay, bx, by), point_segment(ex, ey, ax, ay, bx, by)});
  return r - (p.R[i] + p.R[j]);
}

std::set<std::pair<int, int>> pairs_of(const std::vector<std::int32_t>& start,
                                       const std::vector<std::int32_t>& nbr) {
  std::set<std::pair<int, int>> out;
  for (std::size_t i = 0; i + 1 < start.size(); ++i)
    for (std::int32_t k = start[i]; k < start[i + 1]; ++k) out.insert({int(i), nbr[k]});
  return out;
}

// Every candidate within margin - tol is active, every active one within margin + tol.
void expect_active_are_within(const NeighborList& nl, const Particles& p, const Box& box,
                              double tol) {
  const NeighborList::State st = nl.state();
  const auto active = pairs_of(nl.start(), nl.nbr());
  int inside = 0, outside = 0;
  for (const auto& [i, j] : pairs_of(st.start, st.nbr)) {
    const double g = gap(p, box, i, j);
    const bool on = active.count({i, j}) > 0;
    if (g < nl.margin() - tol) {
      EXPECT_TRUE(on) << i << " " << j << " gap " << g;
    }
    if (g > nl.margin() + tol) {
      EXPECT_FALSE(on) << i << " " << j << " gap " << g;
    }
    (on ? inside : outside) += 1;
  }
  EXPECT_EQ(static_cast<std::size_t>(inside), nl.pairs());
  EXPECT_GT(outside, 0); // the margin leaves candidates out
}

} // namespace

TEST(TwoLevelList, SameBitsAsOneLevel) {
  for (int variant : {0, 1, 2, 3})
    for (const auto& [threads, block] : {std::pair<int, std::size_t>{1, 0}, {1, 512}, {2, 0}}) {
      const Outcome one = run(variant, 0.0, threads, block);
      const Outcome two = run(variant, 0.01, threads, block);
      const std::string at = "variant " + std::to_string(variant) + ", " + std::to_string(threads) +
                             " threads, block " + std::to_string(block);
      EXPECT_EQ(one.refilters, 0u) << at;
      EXPECT_GE(two.refilters, 3u) << at; // filtered again inside the run
      EXPECT_GT(one.builds, 1u) << at;
      EXPECT_EQ(two.builds, one.builds) << at;
      EXPECT_TRUE(testing_support::same_bits(two.x, one.x)) << at;
      EXPECT_TRUE(testing_support::same_bits(two.y, one.y)) << at;
      EXPECT_TRUE(testing_support::same_bits(two.theta, one.theta)) << at;
      ASSERT_EQ(two.samples.size(), one.samples.size());
      for (std::size_t k = 0; k < one.samples.size(); ++k)
        EXPECT_EQ(std::memcmp(&two.samples[k], &one.samples[k], sizeof(Sample)), 0) << at << k;
    }
}

TEST(TwoLevelList, ActivePairsAreTheCandidatesWithinTheMargin) {
  for (double alpha : {0.0, 4.0}) {
    System s = testing_support::sheared(600, alpha, alpha > 0 ? 0.88 : 0.84, 1e-3, 300);
    NeighborList nl(s.nlist.skin(), 0.02);
    const double g = s.heun.box_strain_at(s.step);
    nl.build(s.particles, s.box, g);
    expect_active_are_within(nl, s.particles, s.box, 1e-9);
    // moved by less than the candidates allow and more than the margin does: filtered again
    Particles p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += 0.02 * std::sin(0.7 * double(i));
      p.theta[i] += alpha > 0 ? 0.005 * std::cos(1.3 * double(i)) : 0.0;
    }
    const std::uint64_t builds = nl.builds();
    EXPECT_FALSE(nl.update(p, s.box, g));
    EXPECT_EQ(nl.builds(), builds);
    EXPECT_EQ(nl.refilters(), 1u);
    expect_active_are_within(nl, p, s.box, 1e-9);
  }
}

TEST(TwoLevelList, NoContactOutsideTheActivePairs) {
  for (double alpha : {0.0, 4.0}) {
    // fast shear, so that the active pairs expire every few steps
    // candidates that last (skin 0.5) and active pairs that expire every few steps
    System s = testing_support::sheared(500, alpha, alpha > 0 ? 0.90 : 0.86, 2e-2, 50);
    s.nlist = NeighborList(0.5, 0.005);
    std::uint64_t refilters = 0;
    std::size_t contacts = 0;
    for (int k = 0; k < 300; ++k) {
      s.advance(nullptr);
      NeighborList next = s.nlist; // what the next step's first evaluation reads
      next.update(s.particles, s.box, s.heun.box_strain_at(s.step), alpha == 0.0);
      refilters = std::max(refilters, next.refilters());
      const auto active = pairs_of(next.start(), next.nbr());
      const ref::AllPairs all = ref::all_pairs(s.particles, s.box);
      contacts += all.contacts.size();
      for (const auto& [ij, type] : all.contacts)
        ASSERT_TRUE(active.count(ij))
            << "step " << k << ": contact " << ij.first << " " << ij.second << " not active";
    }
    EXPECT_GT(refilters, 5u) << alpha;
    EXPECT_GT(s.nlist.margin(), 0.005) << alpha; // widened: the active pairs expired fast
    EXPECT_GT(contacts, 300u * 400u) << alpha;
  }
}

// The rods' count of both levels equals the two formulas written out (NeighborList's header:
// eps_i = |non-affine displacement| + a_i (|dtheta_i| + |dgamma|)), particle range by range, by
// the arrays and by type, with displacements and turns spread around both thresholds.
TEST(TwoLevelList, RodCountIsBothFormulas) {
  System s = testing_support::sheared(1024, 4.0, 0.86, 2e-3, 20);
  const double g = s.heun.box_strain_at(s.step);
  NeighborList& nl = s.nlist = NeighborList(s.nlist.skin(), 0.01); // (the margin not adapted)
  nl.build(s.particles, s.box, g);
  ASSERT_TRUE(nl.two_level());
  const NeighborList::State ref = nl.state(); // (the active level was filtered from it)
  Particles p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] += 0.004 * std::sin(0.37 * double(i));
    p.theta[i] += 0.004 * std::cos(0.91 * double(i)); // the turn alone can cross the margin's
  }
  NeighborList::MoveTest t = nl.move_test(p, s.box, g + 1e-4);
  ASSERT_TRUE(t.ok && t.active);
  EXPECT_TRUE(t.candidates_pass); // (just built)
  t.candidates_pass = false;      // both levels' counts
  NeighborList::MoveTest typed = t;
  const Species sp = species_of(p);
  typed.species = true;
  typed.a_of[0] = sp.a[0], typed.a_of[1] = sp.a[1];
  std::int64_t total = 0, total_a = 0;
  for (std::size_t b = 0; b < p.size(); b += 100) {
    const std::size_t e = std::min(p.size(), b + 100);
    std::int64_t expect = 0, expect_a = 0;
    for (std::size_t i = b; i < e; ++i) {
      const double dx = p.x[i] - ref.xr[i] - t.dg * ref.yr[i], dy = p.y[i] - ref.yr[i];
      const double turn = std::abs(p.theta[i] - ref.thr[i]);
      expect += !(std::hypot(dx, dy) + p.a[i] * (turn + std::abs(t.dg)) < t.thresh);
      const double ex = p.x[i] - ref.xr[i] - t.a_dg * ref.yr[i], ey = p.y[i] - ref.yr[i];
      expect_a += !(std::hypot(ex, ey) + p.a[i] * (turn + std::abs(t.a_dg)) < t.a_thresh);
    }
    const std::int64_t want = expect * NeighborList::kCandidateUnit + expect_a;
    EXPECT_EQ(s.nlist.count_moved(t, p, b, e), want) << b;
    EXPECT_EQ(s.nlist.count_moved(typed, p, b, e), want) << b;
    NeighborList::MoveTest alone = typed; // the active count alone
    alone.candidates_pass = true;
    EXPECT_EQ(s.nlist.count_moved(alone, p, b, e), expect_a) << b;
    total += expect, total_a += expect_a;
  }
  EXPECT_EQ(total, 0);    // well inside the candidates' skin
  EXPECT_GT(total_a, 50); // around the margin's threshold
  EXPECT_LT(total_a, static_cast<std::int64_t>(p.size()) - 50);
}

// The filtering runs on the list's threads (from kParallelMin particles): the same active
// pairs, in the same order, on 1, 2 and 3 threads, at a build and at a filtering.
TEST(TwoLevelList, FilterSameOnEveryThreadCount) {
  for (double alpha : {0.0, 4.0}) {
    System s = testing_support::sheared(9000, alpha, alpha > 0 ? 0.88 : 0.84, 1e-3, 40);
    const double g = s.heun.box_strain_at(s.step);
    Particles p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) p.y[i] += 0.01 * std::sin(0.3 * double(i));
    std::vector<std::int32_t> start[2], nbr[2], first[2];
    for (int threads : {1, 2, 3}) {
      NeighborList nl(s.nlist.skin(), 0.01);
      nl.set_threads(threads);
      nl.build(s.particles, s.box, g);
      const auto built = std::make_tuple(nl.start(), nl.nbr(), nl.first());
      EXPECT_FALSE(nl.update(p, s.box, g)); // filtered again, not rebuilt
      ASSERT_EQ(nl.refilters(), 1u);
      if (threads == 1) {
        start[0] = std::get<0>(built), nbr[0] = std::get<1>(built), first[0] = std::get<2>(built);
        start[1] = nl.start(), nbr[1] = nl.nbr(), first[1] = nl.first();
        continue;
      }
      EXPECT_EQ(std::get<0>(built), start[0]) << threads;
      EXPECT_EQ(std::get<1>(built), nbr[0]) << threads;
      EXPECT_EQ(std::get<2>(built), first[0]) << threads;
      EXPECT_EQ(nl.start(), start[1]) << threads;
      EXPECT_EQ(nl.nbr(), nbr[1]) << threads;
      EXPECT_EQ(nl.first(), first[1]) << threads;
    }
    EXPECT_NE(nbr[0], nbr[1]); // the filtering changed the active pairs
  }
}

// The margin adapts to how long the active pairs last (NeighborList::margin): doubled, up to
// skin / 2, at a filtering that came fewer than kShortLife tests after the last one, halved
// back towards the constructor's after more than kLongLife; each time the active pairs are the
// candidates within the new margin.
TEST(TwoLevelList, MarginFollowsHowLongTheActivePairsLast) {
  System s = testing_support::sheared(600, 0.0, 0.84, 1e-3, 300);
  const double g = s.heun.box_strain_at(s.step);
  Particles p = s.particles;
  auto move = [&](double dx) { // every particle along x: eps_i = the distance moved
    for (std::size_t i = 0; i < p.size(); ++i) p.x[i] += dx;
  };
  NeighborList nl(0.4, 0.01); // candidates that outlast every step below
  nl.build(p, s.box, g);
  for (double m : {0.02, 0.04, 0.08}) { // each filtering one test after the last
    move(0.51 * nl.margin());
    EXPECT_FALSE(nl.update(p, s.box, g, true)) << m;
    EXPECT_DOUBLE_EQ(nl.margin(), m);
    expect_active_are_within(nl, p, s.box, 1e-9);
  }
  for (std::uint64_t k = 0; k <= NeighborList::kLongLife; ++k)
    EXPECT_FALSE(nl.update(p, s.box, g, true));
  EXPECT_EQ(nl.refilters(), 3u);
  move(0.51 * nl.margin()); // the active pairs expire after a long life: the margin halved
  EXPECT_FALSE(nl.update(p, s.box, g, true));
  EXPECT_EQ(nl.refilters(), 4u);
  EXPECT_DOUBLE_EQ(nl.margin(), 0.04);
  EXPECT_EQ(nl.builds(), 1u);
  expect_active_are_within(nl, p, s.box, 1e-9);
  NeighborList capped(0.2, 0.08); // doubled, but not past skin / 2
  capped.build(p, s.box, g);
  move(0.041);
  EXPECT_FALSE(capped.update(p, s.box, g, true));
  EXPECT_DOUBLE_EQ(capped.margin(), 0.1);
}

// While the candidates themselves expire within kShortLife tests, a build leaves the list in
// one level (split() false: the candidates are the pairs, one test); a build after a longer
// life splits it again.
TEST(TwoLevelList, OneLevelWhileTheCandidatesExpireFast) {
  System s = testing_support::sheared(600, 0.0, 0.84, 1e-3, 300);
  NeighborList nl(s.nlist.skin(), 0.01); // disks: skin 0.2
  const double g = s.heun.box_strain_at(s.step);
  Particles p = s.particles;
  nl.build(p, s.box, g);
  EXPECT_TRUE(nl.split());
  EXPECT_LT(nl.pairs(), nl.candidate_pairs());
  auto move = [&](double dx) {
    for (std::size_t i = 0; i < p.size(); ++i) p.x[i] += dx;
  };
  move(0.11); // past skin / 2 at the first test: rebuilt after a short life
  EXPECT_TRUE(nl.update(p, s.box, g, true));
  EXPECT_FALSE(nl.split());
  EXPECT_EQ(nl.pairs(), nl.candidate_pairs());
  EXPECT_EQ(nl.nbr(), nl.state().nbr);
  EXPECT_FALSE(nl.move_test(p, s.box, g).active);
  for (std::uint64_t k = 0; k < NeighborList::kShortLife; ++k)
    EXPECT_FALSE(nl.update(p, s.box, g, true));
  EXPECT_EQ(nl.refilters(), 0u);
  move(0.11); // rebuilt after a long life: split again
  EXPECT_TRUE(nl.update(p, s.box, g, true));
  EXPECT_TRUE(nl.split());
  EXPECT_LT(nl.pairs(), nl.candidate_pairs());
  expect_active_are_within(nl, p, s.box, 1e-9);
}

// A renumbering (System::reorder) invalidates the list right after a build: the build that
// follows keeps the levels in use, split or not, instead of reading it as a short life.
TEST(TwoLevelList, RenumberingKeepsTheLevels) {
  System s = testing_support::sheared(600, 0.0, 0.84, 1e-3, 300);
  const double g = s.heun.box_strain_at(s.step);
  NeighborList nl(s.nlist.skin(), 0.01);
  nl.build(s.particles, s.box, g);
  ASSERT_TRUE(nl.split());
  nl.invalidate();
  EXPECT_TRUE(nl.update(s.particles, s.box, g, true));
  EXPECT_TRUE(nl.split());
  nl.invalidate(); // twice in a row (right after a build: not read as a short life)
  EXPECT_TRUE(nl.update(s.particles, s.box, g, true));
  EXPECT_TRUE(nl.split());
  EXPECT_TRUE(nl.update(s.particles, s.box, g + 1.0, true)); // a short life: one level
  EXPECT_FALSE(nl.split());
  nl.invalidate();
  EXPECT_TRUE(nl.update(s.particles, s.box, g + 1.0, true));
  EXPECT_FALSE(nl.split());
}
