// The corrector's wraps: after every step each particle is in the primary cell, 0 <= x < Lx and
// 0 <= y < Ly, whatever chunk it is in and whichever thread corrected it. wrap_outside reads only
// the chunks the corrector marked (integrator.hpp, outside_), so a mark missed anywhere leaves a
// particle outside.
#include <gtest/gtest.h>

#include <cmath>

#include "sheared_state.hpp"

using namespace shearjam;

namespace {

struct Tally {
  long crossings = 0;                  // particles that crossed the box's edge, over all steps
  std::size_t lowest = 0, highest = 0; // the lowest and highest index among them
};

// Advances s by `steps` steps; checks the primary cell after each one and tallies the
// particles that jumped by more than half the box (a wrap through an edge).
Tally run_checked(System& s, int steps) {
  Tally t{0, s.particles.size(), 0};
  for (int k = 0; k < steps; ++k) {
    const Doubles x0 = s.particles.x, y0 = s.particles.y;
    s.advance(nullptr);
    const Particles& p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_TRUE(p.x[i] >= 0.0 && p.x[i] < s.box.Lx && p.y[i] >= 0.0 && p.y[i] < s.box.Ly)
          << "particle " << i << " at step " << s.step;
      if (std::abs(p.y[i] - y0[i]) > 0.5 * s.box.Ly || std::abs(p.x[i] - x0[i]) > 0.5 * s.box.Lx) {
        ++t.crossings;
        t.lowest = std::min(t.lowest, i);
        t.highest = std::max(t.highest, i);
      }
    }
    if (::testing::Test::HasFailure()) break;
  }
  return t;
}

} // namespace

// Disks, rods and pure shear, serially (N = 1024) and by blocks (N = 9000) on 1 and 2 threads,
// sheared fast (rate 1e-2) so that particles cross the top and bottom edges in many chunks.
TEST(Wrap, EveryParticleStaysInThePrimaryCell) {
  for (int variant = 0; variant < 4; ++variant)
    for (int threads : {1, 2}) {
      System s = testing_support::step_variant(variant, 1e-2);
      s.set_threads(threads);
      const Tally t = run_checked(s, 150);
      EXPECT_GT(t.crossings, 20) << "variant " << variant;
      // crossings in the first and the last chunks of particles: marks beyond the first chunk
      EXPECT_LT(t.lowest, kParticleChunk) << "variant " << variant;
      EXPECT_GE(t.highest, s.particles.size() - 2 * kParticleChunk) << "variant " << variant;
    }
  System small = testing_support::sheared(1024, 4.0, 0.90, 1e-2, 0, 0.4995);
  const Tally t = run_checked(small, 150);
  EXPECT_GT(t.crossings, 5);
}
