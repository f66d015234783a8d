// Disks under shear turn all alike, so a run of unsampled steps may apply their common turn
// once at its end (System::advance_unsampled, Heun::defer_turns): the same additions in the
// same order as a turn per step, hence the same bits, rebuilds, stopped one-sweep steps,
// renumbering and a rate that changes every step (oscillatory shear) included.
#include <gtest/gtest.h>

#include <csignal>
#include <string>

#include "same_state.hpp"
#include "sheared_state.hpp"
#include "shearjam/reorder.hpp"

using namespace shearjam;

namespace {

// Two copies of s: one advanced step by step, one by advance_unsampled in calls of the given
// lengths (one longer than the 256 turns Heun keeps, so it flushes inside a call too).
void expect_same_as_each_step(System& s, const std::string& what) {
  System a = s, b = s;
  for (System* x : {&a, &b}) x->heun.set_carry_count(true); // as shearjam run steps
  std::int64_t steps = 0;
  for (const std::int64_t k : {1, 7, 300, 64, 2}) {
    EXPECT_EQ(b.advance_unsampled(k), k) << what;
    EXPECT_EQ(b.heun.turns_pending(), 0u) << what; // flushed on return
    steps += k;
  }
  for (std::int64_t k = 0; k < steps; ++k) a.advance(nullptr);
  EXPECT_EQ(a.step, b.step) << what;
  EXPECT_EQ(a.nlist.builds(), b.nlist.builds()) << what;
  testing_support::expect_same_state(a.particles, a.box, b.particles, b.box, what);
}

} // namespace

TEST(DeferredTurns, SameBitsAsATurnPerStep) {
  {
    System s = testing_support::sheared(1024, 0.0, 0.84, 1e-3, 50); // the serial path
    expect_same_as_each_step(s, "disks, N = 1024");
  }
  {
    // one sweep by blocks of 512 (stopped sweeps at rebuilds), renumbered at rebuilds
    System s = testing_support::sheared(9000, 0.0, 0.84, 1e-3, 0, 0.4995);
    s.heun.set_blocks(0, 512);
    s.reorder_min = 2048;
    expect_same_as_each_step(s, "disks, N = 9000, blocks");
    System a = s;
    a.heun.set_carry_count(true);
    a.advance_unsampled(400);
    EXPECT_GT(a.heun.sweeps(), 300u);
    EXPECT_GT(a.heun.sweeps_stopped(), 0u);
  }
  {
    Config c; // oscillatory shear: a different turn every step
    c.system.N = 1024;
    c.system.alpha = 0.0;
    c.system.phi = 0.84;
    c.shear.protocol = "oscillatory";
    c.shear.amplitude = 0.05;
    c.shear.period = 20.0;
    c.shear.cycles = 2;
    System s(c);
    for (int k = 0; k < 30; ++k) s.advance(nullptr);
    expect_same_as_each_step(s, "disks, oscillatory");
  }
  {
    System s = testing_support::sheared(1024, 4.0, 0.90, 1e-3, 50); // rods: nothing deferred
    expect_same_as_each_step(s, "rods");
  }
}

// A stop request ends the call before its next step; the angles are current on return.
TEST(DeferredTurns, StopRequestEndsTheCall) {
  System s = testing_support::sheared(1024, 0.0, 0.84, 1e-3, 10);
  volatile std::sig_atomic_t stop = 1;
  const std::int64_t step0 = s.step;
  EXPECT_EQ(s.advance_unsampled(100, &stop), 0);
  EXPECT_EQ(s.step, step0);
  System a = s;
  stop = 0;
  EXPECT_EQ(s.advance_unsampled(20, &stop), 20);
  for (int k = 0; k < 20; ++k) a.advance(nullptr);
  EXPECT_EQ(s.heun.turns_pending(), 0u);
  testing_support::expect_same_state(a.particles, a.box, s.particles, s.box, "stop");
}

// A sampled step while turns are pending (a caller of Heun::defer_turns that samples) applies
// them first: the same bits as turning every step.
TEST(DeferredTurns, SampledStepFlushesFirst) {
  System s = testing_support::sheared(1024, 0.0, 0.84, 1e-3, 10);
  System a = s;
  s.heun.defer_turns(s.particles, true);
  for (int k = 0; k < 5; ++k) s.advance(nullptr);
  EXPECT_EQ(s.heun.turns_pending(), 5u);
  Sample x, y;
  s.advance(&x);
  EXPECT_EQ(s.heun.turns_pending(), 0u);
  s.heun.defer_turns(s.particles, false);
  for (int k = 0; k < 5; ++k) a.advance(nullptr);
  a.advance(&y);
  testing_support::expect_same_state(a.particles, a.box, s.particles, s.box, "sampled");
}
