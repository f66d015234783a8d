// Heun's move bound (src/move_bound.hpp): the predictor skips its count of the particles over
// the list's threshold when the carried count's margins and the particles' velocities prove it
// 0. The skipped counts must all be 0 (taken anyway with set_check_move_bound), none skipped
// with a particle beyond the limits (check mode recomputes them from the forces: where the
// bound's slack keeps a count at 0, a skip that ignored a limit shows only there), and the runs
// the same bits as with the bound off, rebuilds and refilters included.
#include <gtest/gtest.h>

#include <string>

#include "same_state.hpp"
#include "sheared_state.hpp"
#include "shearjam/reorder.hpp"

using namespace shearjam;

namespace {

struct Case {
  double alpha, phi; // alpha < 0: step_variant(3), pure shear
  double rate;       // host shear rate (pure shear: its own)
  double skin;       // thin skins rebuild every few steps from the random start
  int threads;
  std::size_t block;   // strip blocks of 512 (the one sweep), or 0: the whole list at once
  double margin = 0.0; // > 0: the list in two levels (refilters of the active pairs)
};

std::string describe(const Case& c) {
  return "alpha " + std::to_string(c.alpha) + ", phi " + std::to_string(c.phi) + ", rate " +
         std::to_string(c.rate) + ", skin " + std::to_string(c.skin) + ", " +
         std::to_string(c.threads) + " thread(s), blocks of " + std::to_string(c.block) +
         ", margin " + std::to_string(c.margin);
}

struct Seen {
  std::uint64_t skipped, corrected, stopped; // predictor's and corrector's counts skipped;
                                             // one-sweep steps stopped by the count
};

// Steps the same system with the bound on (checked) and off.
Seen compare(const Case& c, std::int64_t steps) {
  const std::string what = describe(c);
  System s = c.alpha < 0.0 ? testing_support::step_variant(3, c.rate)
                           : testing_support::sheared(4096, c.alpha, c.phi, c.rate, 3000, 0.4995);
  if (c.block > 0) order_by_blocks(s.particles, s.nlist.list_range(s.particles), 256);
  NeighborList n1(c.skin, c.margin), n2(c.skin, c.margin);
  Particles p1 = s.particles, p2 = s.particles;
  Box b1 = s.box, b2 = s.box;
  Heun h1 = s.heun, h2 = s.heun;
  for (Heun* h : {&h1, &h2}) {
    if (c.block > 0) h->set_blocks(0, c.block);
    h->set_threads(c.threads);
    h->set_carry_count(true);
  }
  n1.set_threads(c.threads);
  n2.set_threads(c.threads);
  h1.set_check_move_bound(true);
  h2.set_move_bound(false);
  for (std::int64_t k = s.step; k < s.step + steps; ++k) {
    Sample m1, m2;
    const bool sampled = k % 25 == 0;
    h1.step(p1, b1, n1, k, sampled ? &m1 : nullptr);
    h2.step(p2, b2, n2, k, sampled ? &m2 : nullptr);
  }
  EXPECT_EQ(h1.bound_failures(), 0u) << what;
  EXPECT_EQ(h2.counts_skipped(), 0u) << what;
  EXPECT_EQ(n1.builds(), n2.builds()) << what;
  EXPECT_EQ(n1.refilters(), n2.refilters()) << what;
  EXPECT_GT(n1.builds(), 2u) << what;
  testing_support::expect_same_state(p1, b1, p2, b2, what);
  EXPECT_EQ(h2.corrector_counts_skipped(), 0u) << what;
  return {h1.counts_skipped(), h1.corrector_counts_skipped(), h1.sweeps_stopped()};
}

} // namespace

// Disks and rods relaxed from their random start (3000 steps), sheared fast enough (1e-3 to
// 1e-2) with skins thin enough (0.05 to 0.4) that the list expires every 40-130 steps, many of
// them at the predicted state (a one-sweep step stopped: the count the bound must not skip);
// one and two threads, one and two levels, by blocks and over the whole list. The bound skips
// counts in every case and never one above 0. (The corrector's skip with its own velocity check
// left out, or with the first stage's, fails here: bound_failures 4, and 1-12 per case.)
TEST(MoveBound, SkipsOnlyCountsOfZeroAndChangesNoBit) {
  const Case cases[] = {
      {0, 0.84, 1e-3, 0.1, 1, 512},      {0, 0.84, 1e-3, 0.2, 2, 512},
      {0, 0.84, 3e-3, 0.2, 1, 512},      {0, 0.84, 3e-3, 0.2, 1, 0},
      {0.01, 0.84, 3e-3, 0.2, 1, 512},   {0.01, 0.84, 1e-2, 0.3, 2, 512},
      {0, 0.84, 3e-3, 0.3, 1, 512, 0.1}, {0, 0.84, 1e-2, 0.4, 1, 512},
  };
  for (const Case& c : cases) {
    const Seen seen = compare(c, 1500);
    EXPECT_GT(seen.skipped, 0u) << describe(c);
    EXPECT_GT(seen.corrected, 0u) << describe(c);
    if (c.block > 0) {
      EXPECT_GE(seen.stopped, 3u) << describe(c);
    }
  }
}

// Fast particles near the threshold (rate 1e-2, thin skins: the list expires every 25-50
// steps): the velocity limits must keep the bound from skipping their counts (with the limits
// ignored, this test sees counts above 0 skipped).
TEST(MoveBound, FastParticlesAreCounted) {
  for (const Case& c : {Case{0, 0.84, 1e-2, 0.05, 1, 512}, Case{0, 0.84, 1e-2, 0.1, 1, 512},
                        Case{0.01, 0.84, 1e-2, 0.1, 1, 512}, Case{0, 0.84, 3e-3, 0.05, 1, 512},
                        Case{0, 0.84, 1e-3, 0.03, 1, 512}, Case{0, 0.84, 3e-3, 0.1, 1, 0}})
    EXPECT_GE(compare(c, 400).stopped + (c.block == 0 ? 3u : 0u), 3u) << describe(c);
}

// Rods at alpha = 4 relaxed as above move too fast for the bound, as in the bench's steady
// states: nothing skipped, the same bits.
TEST(MoveBound, RodsSameBits) {
  const Seen seen = compare({4, 0.80, 1e-3, 0.4, 1, 512, 0.1}, 600);
  EXPECT_GT(seen.stopped, 2u);
}

// Pure shear scales the box at every step: the bound is off (its limits are for simple shear).
TEST(MoveBound, OffUnderPureShear) {
  const Seen seen = compare({-1, 0, 2e-3, 0.05, 1, 512}, 60);
  EXPECT_EQ(seen.skipped, 0u);
  EXPECT_EQ(seen.corrected, 0u);
}
