// Heun::step by blocks runs both evaluations in one sweep (compute_forces_one_sweep: on one
// thread a sweep over the blocks, on several one parallel region, team_sweep): the same bits as
// the two evaluations one after the other (set_one_sweep(false)), list rebuilds at the
// predicted state (the sweep stopped, and on one thread taken back) and wraps through the
// boundary included, and the same blow-up reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "same_state.hpp"
#include "sheared_state.hpp"
#include "shearjam/init.hpp"
#include "shearjam/reorder.hpp"

using namespace shearjam;

namespace {

// Two copies of s's state and integrator stepped side by side, by blocks of `block` particles
// (512: strips, two bands of 9 tiles of 256 per species, a block per tile, numbered as a large
// system is, so that the sweep interleaves the two bands).
struct Twins {
  Particles p1, p2;
  Box b1, b2;
  NeighborList n1, n2;
  Heun h1, h2;
  void step(std::int64_t k) {
    h1.step(p1, b1, n1, k, nullptr);
    h2.step(p2, b2, n2, k, nullptr);
  }
};
Twins twins(System& s, std::size_t block) {
  if (block == 512) {
    order_by_blocks(s.particles, s.nlist.list_range(s.particles), 256);
    s.nlist.invalidate();
  }
  Twins t{s.particles, s.particles, s.box, s.box, s.nlist, s.nlist, s.heun, s.heun};
  t.h1.set_blocks(0, block);
  t.h2.set_blocks(0, block);
  return t;
}

} // namespace

// Small blocks (512 particles: 18 blocks, each a strip half the box high: twins), and the default
// ones (two blocks), on 1, 2 and 3 threads (3: with two blocks, a thread without one).
TEST(OneSweep, SameBitsAsTwoEvaluations) {
  int interleaved = 0; // steps whose sweep took the blocks out of turn (choose_order)
  for (int threads : {1, 2, 3})
  for (int variant : {0, 1, 2, 3}) {
    for (std::size_t block : {std::size_t{512}, kBlockParticles}) {
      System s = testing_support::step_variant(variant, 1e-3);
      ASSERT_EQ(s.heun.threads(), 1);
      Twins t = twins(s, block);
      t.h1.set_threads(threads);
      t.h2.set_threads(threads);
      auto &p1 = t.p1, &p2 = t.p2;
      auto &b1 = t.b1, &b2 = t.b2;
      auto &n1 = t.n1, &n2 = t.n2;
      auto &h1 = t.h1, &h2 = t.h2;
      h2.set_one_sweep(false);
      const std::uint64_t builds0 = n1.builds();
      int builds_differ = 0;
      for (std::int64_t k = s.step; k < s.step + 300; ++k) {
        t.step(k);
        builds_differ += n1.builds() != n2.builds();
        const std::vector<std::int32_t>& order = h1.forces().sweep_order;
        interleaved += !std::is_sorted(order.begin(), order.end());
      }
      const std::string what = std::to_string(variant) + ", block " + std::to_string(block) +
                               ", " + std::to_string(threads) + " threads";
      EXPECT_EQ(builds_differ, 0) << what;
      // most steps ran in one sweep, and some were stopped for a rebuild
      EXPECT_GT(h1.sweeps(), 250u) << what;
      EXPECT_GT(h1.sweeps_stopped(), 0u) << what;
      EXPECT_EQ(h2.sweeps(), 0u) << what;
      EXPECT_GT(n1.builds(), builds0 + 1) << what;
      testing_support::expect_same_state(p1, b1, p2, b2, what);
    }
  }
  EXPECT_GT(interleaved, 0);
}

// Two rods with crossed spines in one block, or in two: the one-sweep step throws the report of
// the two evaluations (the first stage's pair), also when the crossing is found in a block
// whose neighbours have begun their second stage, on one thread and on two.
TEST(OneSweep, BlowUpReportedAsByTwoEvaluations) {
  for (int threads : {1, 2})
  for (std::size_t at : {std::size_t{2}, std::size_t{700}}) {
    std::string report[2];
    for (int one : {0, 1}) {
      Particles p = make_bidisperse(1024, 2.0, 1.0);
      for (std::size_t i = 0; i < 1024; ++i) {
        p.x[i] = 2.0 + 4.0 * static_cast<double>(i % 32);
        p.y[i] = 2.0 + 4.0 * static_cast<double>(i / 32);
        p.theta[i] = 0.1 * static_cast<double>(i % 7);
      }
      p.x[at + 1] = p.x[at], p.y[at + 1] = p.y[at], p.theta[at + 1] = p.theta[at] + 1.2;
      Box box = Box::square(128.0);
      NeighborList nl(0.3);
      Heun h(0.05, 1e-3, p);
      h.set_blocks(0, 256);
      h.set_threads(threads);
      h.set_one_sweep(one == 1);
      try {
        h.step(p, box, nl, 0, nullptr);
        ADD_FAILURE() << "no blow-up reported";
      } catch (const BlowUp& e) {
        report[one] = e.what();
      }
      EXPECT_EQ(h.sweeps_stopped(), one == 1 ? 1u : 0u);
    }
    EXPECT_EQ(report[1], report[0]);
    EXPECT_NE(report[0].find(std::to_string(at) + " and " + std::to_string(at + 1)),
              std::string::npos)
        << report[0];
  }
}

// The one-sweep step with each block's forces in in-flight scratch (ForceField::ring: summed,
// completed and read there, never written to the arrays of N) has the bits of the same sweep
// through the arrays: disks, rods at alpha = 4 and 0.01, pure shear of rods and of disks (whose
// velocities read the torques and spine directions, which stay in the arrays), blocks of 512
// interleaved and the default ones. The scratch holds the blocks in flight only: at most one
// slot per block, where the arrays hold both stages.
TEST(OneSweep, ForcesInFlightScratchChangeNoBit) {
  for (int variant : {0, 1, 2, 3, 4}) {
    for (std::size_t block : {std::size_t{512}, kBlockParticles}) {
      System s = variant == 4 ? testing_support::pure_sheared(9000, 0.0, 0.84)
                              : testing_support::step_variant(variant, 1e-3);
      Twins t = twins(s, block);
      const Heun &h1 = t.h1, &h2 = t.h2;
      t.h2.set_force_ring(false);
      for (std::int64_t k = s.step; k < s.step + 200; ++k) t.step(k);
      const std::string what = std::to_string(variant) + ", block " + std::to_string(block);
      EXPECT_GT(h1.sweeps(), 150u) << what;
      const std::size_t B = h1.forces().split.blocks;
      EXPECT_GT(h1.forces().ring_slots, 0u) << what;
      EXPECT_LE(h1.forces().ring_slots, B) << what; // (a block's stages are never both in flight)
      EXPECT_EQ(h2.forces().ring_slots, 0u) << what;
      testing_support::expect_same_state(t.p1, t.b1, t.p2, t.b2, what);
    }
  }
}

// A pass that asks for particles outside the block being finished is a bug, not a silent read
// of stale arrays.
TEST(OneSweep, RowsOutsideTheBlockThrow) {
  ForceField f;
  f.resize(64);
  double fx[16] = {}, fy[16] = {}, tau[16] = {}, ux[16] = {}, uy[16] = {};
  EXPECT_EQ(f.rows(8, 16).fx, f.fx.data() + 8);
  f.view = {true, 32, 48, {fx, fy, tau, ux, uy}};
  EXPECT_EQ(f.rows(40, 48).uy, uy + 8);
  EXPECT_THROW(f.rows(30, 40), std::logic_error);
  EXPECT_THROW(f.rows(40, 49), std::logic_error);
}
