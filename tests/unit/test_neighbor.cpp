// Validation 9: the production force path (Verlet list built with sheared cells, reused
// across steps under the validity criterion) equals a plain O(N^2) all-images computation:
// the same contact list and types, and forces, torques, virial and energy to 1e-10 of the
// largest entry, at many steps of dense sheared runs that cross the Lees-Edwards reset.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <string>

#include "reference.hpp"
#include "step_vs_reference.hpp"
#include "shearjam/compression.hpp"
#include "sheared_state.hpp"

using namespace shearjam;

class ForcePathVsAllPairs : public ::testing::TestWithParam<double> {};

TEST_P(ForcePathVsAllPairs, ManySteps) {
  const double alpha = GetParam();
  const double phi = alpha == 0.0 ? 0.86 : 0.90;
  // 1500 steps from strain 0.47 cross the offset reset at 0.5. Rate 1e-3 (1e-2 drives dense
  // rods from a random start through each other, which the engine reports as a blow-up).
  // N = 1024: four chunks of 256 particles, so that the forces-only evaluation by blocks can be
  // split into 2 and 4 blocks below.
  System s = testing_support::sheared(1024, alpha, phi, 1e-3, 0, 0.47);
  ForceField f;
  f.resize(s.particles.size());
  ForceTotals tot;
  std::vector<ContactRecord> rec;
  int checks = 0, resets_seen = 0;
  double prev_gamma = s.box.gamma;
  for (int k = 0; k <= 1500; ++k) {
    if (k % 100 == 0) {
      s.box.gamma = lees_edwards_offset(s.strain());
      s.nlist.update(s.particles, s.box, s.strain());
      compute_forces(s.particles, s.box, s.nlist, f, tot, true, &rec);
      const ref::AllPairs r = ref::all_pairs(s.particles, s.box);
      ASSERT_EQ(rec.size(), r.contacts.size()) << "step " << k;
      for (const auto& c : rec) {
        auto it = r.contacts.find({c.i, c.j});
        ASSERT_NE(it, r.contacts.end()) << "contact " << c.i << "-" << c.j << " missing in reference";
        EXPECT_EQ(it->second, c.type);
      }
      double scale = 0.0;
      for (std::size_t i = 0; i < f.fx.size(); ++i)
        scale = std::max({scale, std::abs(r.fx[i]), std::abs(r.fy[i]), std::abs(r.tau[i])});
      ASSERT_GT(scale, 0.0);
      for (std::size_t i = 0; i < f.fx.size(); ++i) {
        EXPECT_NEAR(f.fx[i], r.fx[i], 1e-10 * scale);
        EXPECT_NEAR(f.fy[i], r.fy[i], 1e-10 * scale);
        EXPECT_NEAR(f.tau[i], r.tau[i], 1e-10 * scale);
      }
      // The forces-only path (blocked, vectorised kernels: every Heun predictor and unsampled
      // stage) against the same reference.
      ForceField g;
      g.resize(s.particles.size());
      ForceTotals gt;
      compute_forces(s.particles, s.box, s.nlist, g, gt, false);
      EXPECT_EQ(gt.crossed, 0);
      // evaluated again into the same field: the same bits (the kernels' rows of sums are left
      // at zero after each evaluation, take_rows)
      const ForceField g1 = g;
      compute_forces(s.particles, s.box, s.nlist, g, gt, false);
      EXPECT_EQ(g.fx, g1.fx);
      EXPECT_EQ(g.fy, g1.fy);
      EXPECT_EQ(g.tau, g1.tau);
      for (std::size_t i = 0; i < g.fx.size(); ++i) {
        EXPECT_NEAR(g.fx[i], r.fx[i], 1e-10 * scale);
        EXPECT_NEAR(g.fy[i], r.fy[i], 1e-10 * scale);
        EXPECT_NEAR(g.tau[i], r.tau[i], 1e-10 * scale);
      }
      // The forces-only evaluation by blocks (forces_blocks.cpp, the path of N >= 8192 on any
      // thread count), here in 2 and 4 blocks: against the same reference, the same bits on
      // 1, 2 and 3 threads, and equal to the serial loop but for the order of the sums (to
      // 1e-13 of the largest entry: a few roundings of sums of ~10 terms).
      for (std::size_t block : {512, 256}) {
        ForceField one;
        for (int threads : {1, 2, 3}) {
          ForceField h;
          h.resize(s.particles.size());
          h.threads = threads;
          h.parallel_min = 0;
          h.block_particles = block;
          ASSERT_TRUE(uses_blocks(h, s.particles.size()));
          ForceTotals ht;
          compute_forces(s.particles, s.box, s.nlist, h, ht, false);
          EXPECT_EQ(ht.crossed, 0);
          const ForceField h1 = h;
          compute_forces(s.particles, s.box, s.nlist, h, ht, false);
          EXPECT_EQ(h.fx, h1.fx);
          EXPECT_EQ(h.fy, h1.fy);
          EXPECT_EQ(h.tau, h1.tau);
          EXPECT_EQ(h.split.blocks, 1024 / block);
          EXPECT_GT(h.split.x_first.size(), 0u); // some pairs between blocks
          if (threads == 1) {
            one = h;
            for (std::size_t i = 0; i < h.fx.size(); ++i) {
              EXPECT_NEAR(h.fx[i], r.fx[i], 1e-10 * scale);
              EXPECT_NEAR(h.fy[i], r.fy[i], 1e-10 * scale);
              EXPECT_NEAR(h.tau[i], r.tau[i], 1e-10 * scale);
              EXPECT_NEAR(h.fx[i], g.fx[i], 1e-13 * scale);
              EXPECT_NEAR(h.fy[i], g.fy[i], 1e-13 * scale);
              EXPECT_NEAR(h.tau[i], g.tau[i], 1e-13 * scale);
            }
            continue;
          }
          EXPECT_EQ(h.fx, one.fx) << threads << " threads, block " << block;
          EXPECT_EQ(h.fy, one.fy) << threads << " threads, block " << block;
          EXPECT_EQ(h.tau, one.tau) << threads << " threads, block " << block;
        }
      }
      double vscale = 0.0;
      for (double v : r.virial) vscale = std::max(vscale, std::abs(v));
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(tot.virial[c], r.virial[c], 1e-10 * vscale);
      EXPECT_NEAR(tot.energy, r.energy, 1e-10 * r.energy);
      ++checks;
    }
    s.advance(nullptr);
    resets_seen += s.box.gamma < prev_gamma;
    prev_gamma = s.box.gamma;
  }
  EXPECT_EQ(checks, 16);
  EXPECT_GE(resets_seen, 1);
  EXPECT_GT(s.nlist.builds(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Alphas, ForcePathVsAllPairs, ::testing::Values(0.0, 0.01, 1.0, 4.0));

TEST(NeighborList, SmallBoxFallsBackToAllPairs) {
  // 16 rods: fewer than 3 cells per side, so the build is O(N^2); results must still match.
  System s = testing_support::sheared(16, 1.0, 0.5, 1e-2, 200, 0.2);
  ForceField f;
  f.resize(s.particles.size());
  ForceTotals tot;
  compute_forces(s.particles, s.box, s.nlist, f, tot, true);
  const ref::AllPairs r = ref::all_pairs(s.particles, s.box);
  EXPECT_EQ(tot.contacts, static_cast<std::int64_t>(r.contacts.size()));
  for (std::size_t i = 0; i < f.fx.size(); ++i) EXPECT_NEAR(f.fx[i], r.fx[i], 1e-12);
}

// Both force paths report spines that cross (rods) or coincide (disks) as a blow-up.
TEST(ForcePaths, CrossedSpinesAreReportedByBoth) {
  for (double alpha : {0.0, 2.0}) {
    Particles p = make_bidisperse(2, alpha, 1.0);
    p.x = {10.0, 10.0};
    p.y = {10.0, 10.0};
    p.theta = {0.3, 1.7}; // same centre: rods cross, disks coincide
    const Box box = Box::square(20.0);
    NeighborList nl(0.3);
    nl.build(p, box, 0.0);
    for (int variant : {0, 1, 2}) { // sampled, forces-only, forces-only on 2 threads
      const bool totals = variant == 0;
      ForceField f;
      f.resize(2);
      f.threads = variant == 2 ? 2 : 1;
      f.parallel_min = 0;
      ForceTotals tot;
      compute_forces(p, box, nl, f, tot, totals);
      EXPECT_EQ(tot.crossed, 1) << "alpha " << alpha << " variant " << variant;
      EXPECT_EQ(tot.crossed_i, 0);
      EXPECT_EQ(tot.crossed_j, 1);
    }
  }
}

// The evaluation by blocks reports crossed spines (rods) or coincident centres (disks) inside a
// block and between blocks: 1024 particles on a square lattice of spacing 4 (no contacts), then
// particle 1 moved onto particle 0 (both in block 0); second case, also particle 300 onto
// particle 2 (chunks 1 and 0: blocks 2 and 0 with blocks of 256); third case, that pair alone.
// Counted once each, on any thread count; the first reported in task order (block 0's own
// pairs come first), by particle index (the pairs between blocks run on boundary slots).
TEST(ForcePaths, CrossedSpinesAreReportedByBlocks) {
  for (double alpha : {0.0, 2.0}) {
    for (int variant : {0, 1, 2}) { // 0: inside block 0; 1: and between blocks; 2: between only
      const bool between = variant > 0;
      Particles p = make_bidisperse(1024, alpha, 1.0);
      for (std::size_t i = 0; i < 1024; ++i) {
        p.x[i] = 2.0 + 4.0 * static_cast<double>(i % 32);
        p.y[i] = 2.0 + 4.0 * static_cast<double>(i / 32);
        p.theta[i] = 0.1 * static_cast<double>(i % 7);
      }
      const Box box = Box::square(128.0);
      if (variant < 2) p.x[1] = p.x[0], p.y[1] = p.y[0], p.theta[1] = p.theta[0] + 1.2;
      if (between) p.x[300] = p.x[2], p.y[300] = p.y[2], p.theta[300] = p.theta[2] + 1.2;
      NeighborList nl(0.3);
      nl.build(p, box, 0.0);
      for (int threads : {1, 2, 3}) {
        ForceField f;
        f.resize(1024);
        f.threads = threads;
        f.parallel_min = 0;
        f.block_particles = 256;
        ForceTotals tot;
        compute_forces(p, box, nl, f, tot, false);
        EXPECT_EQ(f.split.blocks, 4u);
        EXPECT_EQ(tot.crossed, variant == 1 ? 2 : 1) << "alpha " << alpha << ", " << threads;
        // by particle index, also when found among the boundary particles' slots
        EXPECT_EQ(tot.crossed_i, variant == 2 ? 2 : 0);
        EXPECT_EQ(tot.crossed_j, variant == 2 ? 300 : 1);
        if (between) {
          ASSERT_EQ(f.split.x_first.size(), 1u); // the only pair between blocks
          EXPECT_EQ(f.split.x_first[0], 2);
          EXPECT_EQ(f.split.x_nbr[0], 300);
        }
      }
    }
  }
}

// compute_forces_then hands every particle to the pass exactly once, after every force is final
// (the pass sees the forces compute_forces gives, bit for bit), on the serial path and by blocks
// on 1, 2 and 3 threads; when spines crossed the serial path does not call the pass at all, and
// by blocks (which runs it on each block as soon as that block is final) never twice.
TEST(ForcePaths, PassAfterForcesSeesFinalForcesOnce) {
  for (double alpha : {0.0, 4.0}) {
    System s = testing_support::sheared(1024, alpha, alpha == 0.0 ? 0.84 : 0.90, 1e-3, 200, 0.1);
    const Particles& p = s.particles;
    const std::size_t n = p.size();
    for (bool blocks : {false, true})
      for (int threads : {1, 2, 3}) {
        ForceField ref, f;
        for (ForceField* g : {&ref, &f}) {
          g->resize(n);
          g->threads = threads;
          if (blocks) g->parallel_min = 0, g->block_particles = 256;
        }
        ForceTotals tot_ref, tot;
        compute_forces(p, s.box, s.nlist, ref, tot_ref, false);
        ASSERT_TRUE(std::any_of(ref.fx.begin(), ref.fx.end(), [](double v) { return v != 0.0; }));
        std::vector<int> seen(n, 0);
        std::vector<double> fx(n), fy(n), tau(n);
        compute_forces_then(p, s.box, s.nlist, f, tot, [&](std::size_t b, std::size_t e) {
          for (std::size_t i = b; i < e; ++i) {
            ++seen[i];
            fx[i] = f.fx[i], fy[i] = f.fy[i], tau[i] = f.tau[i];
          }
        });
        const std::string where = "alpha " + std::to_string(alpha) + (blocks ? ", blocks" : "") +
                                  ", threads " + std::to_string(threads);
        EXPECT_EQ(uses_blocks(f, n), blocks) << where;
        EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; })) << where;
        EXPECT_EQ(std::memcmp(fx.data(), ref.fx.data(), n * sizeof(double)), 0) << where;
        EXPECT_EQ(std::memcmp(fy.data(), ref.fy.data(), n * sizeof(double)), 0) << where;
        EXPECT_EQ(std::memcmp(tau.data(), ref.tau.data(), n * sizeof(double)), 0) << where;
        EXPECT_EQ(tot.crossed, 0);
      }
  }
  // crossed spines (particle 1 onto particle 0): reported, and the pass never runs
  Particles p = make_bidisperse(1024, 2.0, 1.0);
  for (std::size_t i = 0; i < 1024; ++i) {
    p.x[i] = 2.0 + 4.0 * static_cast<double>(i % 32);
    p.y[i] = 2.0 + 4.0 * static_cast<double>(i / 32);
  }
  p.x[1] = p.x[0], p.y[1] = p.y[0], p.theta[1] = p.theta[0] + 1.2;
  const Box box = Box::square(128.0);
  NeighborList nl(0.3);
  nl.build(p, box, 0.0);
  for (bool blocks : {false, true})
    for (int threads : {1, 2}) {
      ForceField f;
      f.resize(1024);
      f.threads = threads;
      if (blocks) f.parallel_min = 0, f.block_particles = 256;
      ForceTotals tot;
      std::vector<std::atomic<int>> seen(1024);
      compute_forces_then(p, box, nl, f, tot, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) ++seen[i];
      });
      EXPECT_EQ(tot.crossed, 1);
      int calls = 0, twice = 0;
      for (const auto& c : seen) calls += c.load(), twice += c.load() > 1;
      if (!blocks) {
        EXPECT_EQ(calls, 0) << threads << " threads";
      }
      EXPECT_EQ(twice, 0) << (blocks ? "blocks, " : "") << threads << " threads";
    }
}

// update() in two halves (move_test, count_moved over chunks, update_counted) takes the same
// decision as update() at every step: under shear (the strain growing, the offset at the state's)
// and with the box sides changing (the scaled test), from an unbuilt list, with rebuilds
// on the way; for disks also with the test's disks flag (count_moved then reads no angle).
TEST(NeighborList, UpdateInTwoHalvesDecidesAsUpdate) {
  for (int variant : {0, 1, 2, 3}) {
    const bool scaled = variant % 2 == 1, disks = variant >= 2;
    System s = testing_support::sheared(512, disks ? 0.0 : 2.0, 0.80, 1e-3, 100);
    Particles& p = s.particles;
    Box box = s.box;
    NeighborList whole(0.3), halves(0.3);
    const double g0 = s.strain();
    std::uint64_t rebuilds = 0;
    for (int k = 0; k < 60; ++k) {
      const double g = scaled ? g0 : g0 + 2e-3 * k;
      if (scaled) box.Lx = box.Ly = s.box.Lx * (1.0 - 2e-4 * k);
      else box.gamma = lees_edwards_offset(g);
      for (std::size_t i = 0; i < p.size(); ++i) { // a non-affine drift, growing
        p.x[i] += 2e-3 * std::sin(0.7 * static_cast<double>(i) + k);
        p.y[i] += 2e-3 * std::cos(1.3 * static_cast<double>(i) - k);
        p.theta[i] += 1e-3 * std::sin(static_cast<double>(i));
      }
      const bool a = whole.update(p, box, g);
      NeighborList::MoveTest t = halves.move_test(p, box, g);
      t.disks = disks;
      std::int64_t moved = 0;
      for (std::size_t b = 0; b < p.size(); b += 100)
        moved += t.ok ? halves.count_moved(t, p, b, std::min(p.size(), b + 100)) : 0;
      const bool b = halves.update_counted(p, box, g, t, moved);
      EXPECT_EQ(a, b) << (scaled ? "scaled" : "sheared") << (disks ? ", disks" : "") << ", step "
                      << k;
      EXPECT_EQ(whole.builds(), halves.builds());
      EXPECT_EQ(whole.nbr(), halves.nbr());
      rebuilds += a;
    }
    EXPECT_GT(rebuilds, 2u) << variant; // the first build and more
    EXPECT_LT(rebuilds, 50u);
  }
}

// The neighbour list under isotropic compression (the box shrinking every step, validity by
// NeighborList::scaled_test): at every 5th of 250 Heun steps compressing phi 0.45 -> 0.74
// (rate 5e-2, the jam "rate" protocol's flow, fast, so that the affine shrink and not the
// non-affine motion decides the rebuilds: without its shrink term the list misses contacts of
// the rods, checked)
// the listed contacts are exactly the O(N^2) reference's and the forces agree to 1e-10 of the
// largest, with the list reused in between.
class CompressionVsAllPairs : public ::testing::TestWithParam<double> {};

TEST_P(CompressionVsAllPairs, ManySteps) {
  const double alpha = GetParam();
  System s = testing_support::sheared(256, alpha, 0.45, 1e-3, 200);
  const double rate = 5e-2;
  const std::int64_t steps = 250;
  Heun heun(s.config.integrator.dt, Flow{IsotropicCompression{rate}}, s.particles);
  heun.set_box_length_origin(s.box.Lx);
  s.box.gamma = 0.0;
  s.nlist.invalidate();
  const auto builds0 = s.nlist.builds();
  int checks = 0;
  for (std::int64_t k = 0; k <= steps; ++k) {
    heun.begin(s.particles, s.box, s.nlist, k);
    if (k % 5 == 0) {
      testing_support::expect_step_matches_reference(s.particles, s.box, s.nlist, heun, k);
      if (::testing::Test::HasFatalFailure()) return;
      ++checks;
    }
    heun.finish(s.particles, s.box, s.nlist, k);
  }
  EXPECT_EQ(checks, 51);
  EXPECT_NEAR(phi_of(s.particles, s.box.Lx), 0.45 * std::exp(2 * rate * 0.02 * (steps + 1)), 1e-12);
  const auto builds = s.nlist.builds() - builds0;
  EXPECT_GT(builds, 1u);
  EXPECT_LT(builds, static_cast<std::uint64_t>(steps)); // reused between rebuilds
}

INSTANTIATE_TEST_SUITE_P(Alphas, CompressionVsAllPairs, ::testing::Values(0.0, 1.0, 4.0));

// The observables are those of simple shear: a compression step refuses to sample, and it
// needs the starting box side.
TEST(CompressionFlow, RefusesSamplingAndAMissingBoxOrigin) {
  System s = testing_support::sheared(64, 1.0, 0.5, 1e-3, 0);
  Heun heun(0.02, Flow{IsotropicCompression{1e-3}}, s.particles);
  Sample smp;
  EXPECT_THROW(heun.begin(s.particles, s.box, s.nlist, 0), std::logic_error);
  heun.set_box_length_origin(s.box.Lx);
  EXPECT_THROW(heun.begin(s.particles, s.box, s.nlist, 0, &smp), std::logic_error);
  EXPECT_NO_THROW(heun.step(s.particles, s.box, s.nlist, 0, nullptr));
}
