// Species tables (species.hpp): the per-particle constants of a two-species system read by
// type. The tables must hold exactly the arrays' values, be refused for any other
// polydispersity, and change no bit of a run on any path that reads them (the packing of the
// serial and the blocked forces-only kernels, the velocities of simple and pure shear, disks
// and rods, the list's count of rods; sampled steps; one sweep; two threads).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "same_state.hpp"
#include "sheared_state.hpp"
#include "shearjam/reorder.hpp"
#include "shearjam/species.hpp"

using namespace shearjam;

TEST(Species, TablesHoldEachTypesConstants) {
  for (double alpha : {0.0, 0.01, 4.0}) {
    const Particles p = make_bidisperse(64, alpha, 1.4);
    const Species s = species_of(p);
    ASSERT_TRUE(s.on) << alpha;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int k = p.type[i];
      EXPECT_EQ(s.R[k], p.R[i]);
      EXPECT_EQ(s.a[k], p.a[i]);
      EXPECT_EQ(s.I[k], p.I[i]);
      EXPECT_EQ(s.inv_area[k], 1.0 / p.area[i]);
      EXPECT_EQ(s.e[k], p.dI[i] / p.I[i]);
    }
    EXPECT_EQ(s.R[0], 0.5);
    EXPECT_EQ(s.R[1], 0.7);
    // Mobility and Heun's field carry them
    EXPECT_EQ(Mobility(p).species, s);
  }
  // one species (radius ratio 1): on, every particle of type 0
  EXPECT_TRUE(species_of(make_bidisperse(10, 2.0, 1.0)).on);
}

TEST(Species, RefusedUnlessEveryParticleHasItsTypesConstants) {
  const Particles base = make_bidisperse(64, 2.0, 1.4);
  auto off_after = [&](auto change) {
    Particles p = base;
    change(p);
    return !species_of(p).on;
  };
  EXPECT_TRUE(off_after([](Particles& p) { p.R[40] = std::nextafter(p.R[40], 1.0); }));
  EXPECT_TRUE(off_after([](Particles& p) { p.a[3] = std::nextafter(p.a[3], 0.0); }));
  EXPECT_TRUE(off_after([](Particles& p) { p.area[5] *= 1.0 + 1e-15; }));
  EXPECT_TRUE(off_after([](Particles& p) { p.I[63] = std::nextafter(p.I[63], 0.0); }));
  EXPECT_TRUE(off_after([](Particles& p) { p.dI[0] = std::nextafter(p.dI[0], 0.0); }));
  EXPECT_TRUE(off_after([](Particles& p) { p.type[7] = 2; }));
  EXPECT_TRUE(off_after([](Particles& p) { p.type[7] = 1; })); // a small particle called big
  EXPECT_TRUE(off_after([](Particles& p) { p.resize(0); }));
  EXPECT_TRUE(off_after([](Particles& p) { p.type.clear(); }));
}

// Each system stepped with the tables and with the arrays (Heun::set_species_tables(false))
// from the same state: the same bits after 60 steps, every tenth sampled.
TEST(Species, SameBitsAsTheArrays) {
  struct Case {
    int variant; // step_variant (9000 particles: blocks), or -1..-3 for N = 1024 (serial)
    int threads;
    std::size_t block; // blocks of the split (512: the one sweep over 18 strips on one thread)
  };
  const Case cases[] = {{0, 1, 512},
                        {1, 1, 512},
                        {2, 1, 512},
                        {3, 1, 512},
                        {0, 2, kBlockParticles},
                        {1, 2, kBlockParticles},
                        {3, 2, kBlockParticles},
                        {-1, 1, kBlockParticles},
                        {-2, 1, kBlockParticles},
                        {-3, 1, kBlockParticles}};
  for (const Case& c : cases) {
    System s = c.variant >= 0 ? testing_support::step_variant(c.variant, 2e-3)
               : c.variant == -3
                   ? testing_support::pure_sheared(1024, 4.0, 0.85)
                   : testing_support::sheared(1024, c.variant == -1 ? 0.0 : 4.0, 0.86, 2e-3, 0);
    if (c.block == 512) order_by_blocks(s.particles, s.nlist.list_range(s.particles), 256);
    const std::string what = "variant " + std::to_string(c.variant) + ", " +
                             std::to_string(c.threads) + " thread(s), blocks of " +
                             std::to_string(c.block);
    Particles p1 = s.particles, p2 = s.particles;
    Box b1 = s.box, b2 = s.box;
    NeighborList n1 = s.nlist, n2 = s.nlist;
    Heun h1 = s.heun, h2 = s.heun;
    ASSERT_TRUE(h1.forces().species.on) << what;
    h2.set_species_tables(false);
    ASSERT_FALSE(h2.forces().species.on) << what;
    for (Heun* h : {&h1, &h2}) {
      h->set_blocks(0, c.block);
      h->set_threads(c.threads);
      h->set_carry_count(true);
    }
    n1.set_threads(c.threads);
    n2.set_threads(c.threads);
    for (std::int64_t k = s.step; k < s.step + 60; ++k) {
      Sample m1, m2;
      const bool sampled = k % 10 == 0;
      h1.step(p1, b1, n1, k, sampled ? &m1 : nullptr);
      h2.step(p2, b2, n2, k, sampled ? &m2 : nullptr);
      if (!sampled) continue;
      // the dissipative stress and the rotation rate come from the sampled velocities
      EXPECT_EQ(m1.p_dis[1], m2.p_dis[1]) << what;
      EXPECT_EQ(m1.rotation_rate, m2.rotation_rate) << what;
    }
    EXPECT_EQ(n1.builds(), n2.builds()) << what;
    testing_support::expect_same_state(p1, b1, p2, b2, what);
  }
}

// The list's count of rods by type equals the count over p.a, particle range by particle
// range, with displacements and turns spread around the threshold (where a_i decides).
TEST(Species, ListCountByTypeIsTheArraysCount) {
  System s = testing_support::sheared(1024, 4.0, 0.86, 2e-3, 20);
  const Species sp = species_of(s.particles);
  ASSERT_TRUE(sp.on);
  s.nlist = NeighborList(s.nlist.skin(), default_margin(4.0)); // (its first build: two levels)
  s.nlist.build(s.particles, s.box, s.heun.box_strain_at(s.step));
  Particles p = s.particles;
  std::uint64_t z = 12345;
  auto uniform = [&z] { // splitmix64, in [-1, 1)
    z += 0x9e3779b97f4a7c15ull;
    std::uint64_t r = z;
    r = (r ^ (r >> 30)) * 0xbf58476d1ce4e5b9ull;
    r = (r ^ (r >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((r ^ (r >> 31)) >> 11) * 0x1.0p-52 - 1.0;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] += 0.08 * uniform();
    p.theta[i] += 0.05 * uniform();
  }
  NeighborList::MoveTest arrays = s.nlist.move_test(p, s.box, s.heun.box_strain_at(s.step));
  ASSERT_TRUE(arrays.ok);
  arrays.candidates_pass = false; // (both levels' counts)
  NeighborList::MoveTest typed = arrays;
  typed.species = true;
  typed.a_of[0] = sp.a[0];
  typed.a_of[1] = sp.a[1];
  std::int64_t total = 0;
  for (std::size_t b = 0; b < p.size(); b += 100) {
    const std::size_t e = std::min(p.size(), b + 100);
    const std::int64_t c = s.nlist.count_moved(arrays, p, b, e);
    EXPECT_EQ(s.nlist.count_moved(typed, p, b, e), c) << b;
    total += c / NeighborList::kCandidateUnit; // (System's list has two levels)
  }
  ASSERT_TRUE(arrays.active);
  // neither none nor all: the threshold falls inside the spread
  EXPECT_GT(total, 50);
  EXPECT_LT(total, static_cast<std::int64_t>(p.size()) - 50);
}
