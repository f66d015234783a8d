// Threads change no bit: whole Heun runs on 1, 2 and 3 threads end in identical states
// (positions, angles, list rebuilds) and identical samples. N = 9000, above kParallelMin = 8192,
// so that every threaded loop really splits (36 chunks of 256 particles, an odd last one), with
// list rebuilds, renumberings along rows (N >= kReorderMin), sampled steps, particles wrapping
// through the Lees-Edwards boundary and a reset of the offset during the run; and a pure-shear
// run, its box deforming at every step.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include <algorithm>
#include <array>
#include <cmath>

#include "same_state.hpp"
#include "sheared_state.hpp"
#include "shearjam/init.hpp"
#include "shearjam/parallel.hpp"

using namespace shearjam;

namespace {

struct Outcome {
  shearjam::Doubles x, y, theta;
  std::uint64_t builds = 0;
  std::vector<std::int32_t> tag;
  std::vector<Sample> samples;
};

// steady shear from strain 0.4995 (the offset resets within the run), or pure shear from the
// random start (the box deforming at every step: the scaled predictor/corrector and list check)
Outcome run_on(int threads, double alpha, double phi, bool pure = false) {
  System s = pure ? testing_support::pure_sheared(9000, alpha, phi)
                  : testing_support::sheared(9000, alpha, phi, 1e-3, 0, 0.4995);
  s.set_threads(threads);
  Outcome o;
  o.samples = testing_support::advance_sampled(s, 400, 100);
  o.x = s.particles.x;
  o.y = s.particles.y;
  o.theta = s.particles.theta;
  o.builds = s.nlist.builds();
  o.tag = s.particles.tag;
  return o;
}

using testing_support::same_bits;

} // namespace

class ThreadsChangeNoBit : public ::testing::TestWithParam<double> {};

void expect_same_for_every_count(double alpha, double phi, bool pure) {
  const Outcome one = run_on(1, alpha, phi, pure);
  EXPECT_GT(one.builds, 2u); // rebuilds happened inside the run
  EXPECT_FALSE(one.tag.empty()); // and renumberings (reorder.hpp)
  for (int threads : {2, 3}) {
    const Outcome t = run_on(threads, alpha, phi, pure);
    EXPECT_TRUE(same_bits(t.x, one.x)) << threads << " threads";
    EXPECT_TRUE(same_bits(t.y, one.y)) << threads << " threads";
    EXPECT_TRUE(same_bits(t.theta, one.theta)) << threads << " threads";
    EXPECT_EQ(t.builds, one.builds);
    EXPECT_EQ(t.tag, one.tag);
    ASSERT_EQ(t.samples.size(), one.samples.size());
    for (std::size_t k = 0; k < one.samples.size(); ++k) {
      EXPECT_EQ(std::memcmp(t.samples[k].p_el, one.samples[k].p_el, sizeof one.samples[k].p_el), 0);
      EXPECT_EQ(t.samples[k].energy, one.samples[k].energy);
      EXPECT_EQ(t.samples[k].nematic_c, one.samples[k].nematic_c);
      EXPECT_EQ(t.samples[k].rotation_rate, one.samples[k].rotation_rate);
    }
  }
}

TEST_P(ThreadsChangeNoBit, WholeRun) {
  const double alpha = GetParam();
  expect_same_for_every_count(alpha, alpha == 0.0 ? 0.84 : 0.90, false);
}

TEST(ThreadsChangeNoBitPureShear, WholeRun) { expect_same_for_every_count(1.0, 0.85, true); }

INSTANTIATE_TEST_SUITE_P(Alphas, ThreadsChangeNoBit, ::testing::Values(0.0, 0.01, 4.0));

// Heun::step without a sample predicts inside the first evaluation's pass (block by block, as
// soon as a block's forces are final); begin + finish predict in a pass of their own after it.
// The same bits, list rebuilds included, by blocks (N = 9000: two blocks) on 2 threads, under
// steady shear (disks, rods) and pure shear (the box deforming: the scaled predictor and test).
TEST(HeunStep, PredictorInTheFirstPassIsBeginPlusFinish) {
  for (int variant : {0, 1, 2}) {
    System s = variant < 2 ? testing_support::sheared(9000, variant == 0 ? 0.0 : 4.0,
                                                      variant == 0 ? 0.84 : 0.90, 1e-3, 0, 0.4995)
                           : testing_support::pure_sheared(9000, 1.0, 0.85);
    s.set_threads(2);
    Particles p1 = s.particles, p2 = s.particles;
    Box b1 = s.box, b2 = s.box;
    NeighborList n1 = s.nlist, n2 = s.nlist;
    Heun h1 = s.heun, h2 = s.heun;
    const std::uint64_t builds0 = n1.builds();
    int builds_differ = 0; // after a step: a rebuild decided at the same stage of the same step
    for (std::int64_t k = s.step; k < s.step + 300; ++k) {
      h1.step(p1, b1, n1, k, nullptr);
      h2.begin(p2, b2, n2, k);
      h2.finish(p2, b2, n2, k);
      builds_differ += n1.builds() != n2.builds();
    }
    EXPECT_EQ(builds_differ, 0) << variant;
    EXPECT_TRUE(uses_blocks(h1.forces(), p1.size()));
    EXPECT_GT(n1.builds(), builds0 + 1) << variant; // rebuilds decided inside the pass
    EXPECT_EQ(n1.builds(), n2.builds()) << variant;
    testing_support::expect_same_state(p1, b1, p2, b2, std::to_string(variant));
  }
}

// A Heun of disks skips the torques' zero fills by blocks (they only ever hold +0): after many
// steps with rebuilds, its forces at the configuration equal a fresh field's (which fills
// them), bit for bit, torques included, under steady shear (the torques unread) and pure
// shear (read by the velocities). (The second stage's rates in a stack buffer, also session 18,
// are checked by the golden summaries and the O(N^2) and thread tests: same bits.)
TEST(HeunStep, DiskTorquesStayZeroWithoutTheirFills) {
  for (const bool pure : {false, true}) {
    Config c;
    c.system.N = 9000;
    c.system.alpha = 0.0;
    c.system.phi = 0.84;
    c.shear.rate = 2e-3;
    if (pure) c.shear.protocol = "pure", c.shear.strain = 1.0, c.shear.discard = 0.0;
    System s(c);
    s.set_threads(2);
    for (int k = 0; k < 300; ++k) s.advance(nullptr);
    ASSERT_TRUE(uses_blocks(s.heun.forces(), s.particles.size()));
    ASSERT_GT(s.nlist.builds(), 2u) << pure;
    s.heun.begin(s.particles, s.box, s.nlist, s.step);
    ForceField fresh;
    fresh.resize(s.particles.size());
    fresh.threads = 2;
    std::fill(fresh.tau.begin(), fresh.tau.end(), 1.0); // filled by the evaluation, not resize
    ForceTotals tot;
    compute_forces(s.particles, s.box, s.nlist, fresh, tot, false);
    EXPECT_TRUE(same_bits(s.heun.forces().fx, fresh.fx)) << pure;
    EXPECT_TRUE(same_bits(s.heun.forces().fy, fresh.fy)) << pure;
    EXPECT_TRUE(same_bits(s.heun.forces().tau, fresh.tau)) << pure;
    EXPECT_TRUE(std::all_of(fresh.tau.begin(), fresh.tau.end(),
                            [](double t) { return t == 0.0 && !std::signbit(t); }));
  }
}

// Every per-particle array of doubles starts at a cache line (aligned.hpp), also after a copy
// and after a checkpoint's round trip, so no line holds two threads' chunks of particles.
TEST(Threads, ParticleArraysStartAtACacheLine) {
  const auto at_line = [](const Doubles& v) {
    return reinterpret_cast<std::uintptr_t>(v.data()) % 64 == 0;
  };
  System s = testing_support::sheared(9000, 4.0, 0.90, 1e-3, 2);
  const System restored(s.config, s.state());
  for (const Particles* p : {static_cast<const Particles*>(&s.particles), &restored.particles}) {
    const Particles copy = *p;
    for (const Particles* q : {p, &copy})
      for (const Doubles* v : {&q->x, &q->y, &q->theta, &q->R, &q->a, &q->area, &q->I, &q->dI})
        EXPECT_TRUE(at_line(*v));
  }
  const ForceField& f = s.heun.forces();
  for (const Doubles* v : {&f.fx, &f.fy, &f.tau, &f.ux, &f.uy, &f.slot_sums, &f.block_sums})
    EXPECT_TRUE(at_line(*v));
}

TEST(Threads, ZeroMeansEveryCore) {
  EXPECT_GE(resolve_threads(0), 1);
  EXPECT_EQ(resolve_threads(3), 3);
}

// order_by_rows renumbers within each species only (the multiset of positions and angles of a
// species is unchanged, shapes stay with their indices) and leaves each species sorted by
// (row, x).
TEST(OrderByRows, PermutesWithinSpeciesIntoRowOrder) {
  Particles p = make_bidisperse(400, 2.0, 1.4);
  std::uint64_t s = 7;
  auto u = [&] { // a small LCG: any spread of values will do
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  for (std::size_t i = 0; i < p.size(); ++i) p.x[i] = 30 * u(), p.y[i] = 30 * u(), p.theta[i] = u();
  const Particles before = p;
  const double h = 3.7;
  order_by_rows(p, h);
  EXPECT_EQ(p.R, before.R);
  EXPECT_EQ(p.a, before.a);
  for (std::size_t b : {std::size_t{0}, std::size_t{200}}) {
    std::vector<std::array<double, 3>> was, now;
    for (std::size_t i = b; i < b + 200; ++i) {
      was.push_back({before.x[i], before.y[i], before.theta[i]});
      now.push_back({p.x[i], p.y[i], p.theta[i]});
    }
    std::sort(was.begin(), was.end());
    auto sorted_now = now;
    std::sort(sorted_now.begin(), sorted_now.end());
    EXPECT_EQ(was, sorted_now) << "species starting at " << b;
    for (std::size_t k = 1; k < now.size(); ++k) {
      const double r0 = std::floor(now[k - 1][1] / h), r1 = std::floor(now[k][1] / h);
      EXPECT_TRUE(r0 < r1 || (r0 == r1 && now[k - 1][0] <= now[k][0])) << k;
    }
  }
}
