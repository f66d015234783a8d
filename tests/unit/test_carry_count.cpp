// Heun::set_carry_count: the corrector counts the particles over the list's threshold at the
// state after the step, and the next step's list test takes that count instead of a pass of its
// own. The count must be the one a fresh pass gives (wraps through the boundary included), and
// the runs must be the same bits as without it, rebuilds included.
#include <gtest/gtest.h>

#include <string>

#include "same_state.hpp"
#include "sheared_state.hpp"
#include "shearjam/reorder.hpp"

using namespace shearjam;

namespace {

// Thin skins: with 0.05 the list expires every few steps from the random start, nearly always
// at a predicted state, so the count carried is 0 and most one-sweep steps run to their end;
// with 0.002 it expires at every step, often only at the corrected state (a count above 0).
constexpr double kThinSkins[] = {0.05, 0.002};

// What the list test of step n would count in a pass of its own (first_setup's test).
std::int64_t fresh_count(const Heun& h, const Particles& p, const Box& box, const NeighborList& nl,
                         std::int64_t n) {
  Box b = box;
  if (!flow_is_shear(h.flow())) h.set_box_sides(b, n);
  const double g = h.box_strain_at(n);
  b.gamma = lees_edwards_offset(g);
  NeighborList::MoveTest t = nl.move_test(p, b, g);
  t.disks = p.a[0] == 0.0;
  return t.ok ? nl.count_moved(t, p, 0, p.size()) : -1;
}

} // namespace

// Disks, rods (alpha = 4 and 0.01) and pure shear; one and two threads; strip blocks of 512
// (the one sweep, stopped at rebuilds) and the default blocks; every tenth step sampled.
TEST(CarryCount, IsTheFreshCountAndChangesNoBit) {
  int over = 0; // steps whose carried count was above 0 (the next step rebuilt from it)
  for (int variant : {0, 1, 2, 3}) {
    for (int run = 0; run < 4; ++run) {
      const int threads = 1 + run % 2;
      const double skin = kThinSkins[run / 2];
      const std::size_t block = threads == 1 ? 512 : kBlockParticles;
      System s = testing_support::step_variant(variant, 2e-3);
      if (block == 512) order_by_blocks(s.particles, s.nlist.list_range(s.particles), 256);
      NeighborList n1(skin), n2(skin);
      Particles p1 = s.particles, p2 = s.particles;
      Box b1 = s.box, b2 = s.box;
      Heun h1 = s.heun, h2 = s.heun;
      for (Heun* h : {&h1, &h2}) {
        h->set_blocks(0, block);
        h->set_threads(threads);
      }
      n1.set_threads(threads);
      n2.set_threads(threads);
      h1.set_carry_count(true);
      const std::string what = "variant " + std::to_string(variant) + ", " +
                               std::to_string(threads) + " thread(s), skin " + std::to_string(skin);
      int builds_differ = 0, counts_differ = 0;
      const std::int64_t steps = run < 2 ? 150 : 40; // (0.002: two builds per step)
      for (std::int64_t k = s.step; k < s.step + steps; ++k) {
        Sample m1, m2;
        const bool sampled = k % 10 == 0;
        h1.step(p1, b1, n1, k, sampled ? &m1 : nullptr);
        h2.step(p2, b2, n2, k, sampled ? &m2 : nullptr);
        builds_differ += n1.builds() != n2.builds();
        const std::int64_t carried = h1.carried_count(k + 1);
        if (carried >= 0) counts_differ += carried != fresh_count(h1, p1, b1, n1, k + 1);
        over += carried > 0;
      }
      EXPECT_EQ(builds_differ, 0) << what;
      EXPECT_EQ(counts_differ, 0) << what;
      EXPECT_GE(h1.counts_taken(), static_cast<std::uint64_t>(steps - 1)) << what;
      EXPECT_EQ(h2.counts_taken(), 0u) << what;
      EXPECT_GT(n1.builds(), 5u) << what;
      testing_support::expect_same_state(p1, b1, p2, b2, what);
    }
  }
  EXPECT_GT(over, 0);
}

// The count is not taken for another step, after the list was invalidated or rebuilt, or once
// forgotten: each of those steps counts in a pass of its own.
TEST(CarryCount, TakenOnlyForTheNextStepAndTheSameList) {
  System s = testing_support::step_variant(0, 2e-3);
  Heun& h = s.heun;
  h.set_carry_count(true);
  s.advance(nullptr);
  s.advance(nullptr);
  EXPECT_EQ(h.counts_taken(), 1u);
  EXPECT_GE(h.carried_count(s.step), 0);
  h.step(s.particles, s.box, s.nlist, s.step + 1, nullptr); // not the step it was carried to
  EXPECT_EQ(h.counts_taken(), 1u);
  s.step += 2;
  s.nlist.invalidate();
  s.advance(nullptr);
  EXPECT_EQ(h.counts_taken(), 1u);
  s.advance(nullptr);
  EXPECT_EQ(h.counts_taken(), 2u);
  s.nlist.build(s.particles, s.box, h.box_strain_at(s.step));
  s.advance(nullptr);
  EXPECT_EQ(h.counts_taken(), 2u);
  h.forget_count();
  EXPECT_EQ(h.carried_count(s.step), -1);
  s.advance(nullptr);
  EXPECT_EQ(h.counts_taken(), 2u);
  s.advance(nullptr);
  EXPECT_EQ(h.counts_taken(), 3u);
}
