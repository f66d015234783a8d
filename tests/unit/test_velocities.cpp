// The velocity update's fast path for disks (velocities_disks, simple shear) against the
// general loop it replaces, bit for bit, and against the closed form of Eq. 18-19 for a disk:
// v = rate y x + F / A, omega = -rate / 2 (a disk has no torque and f(theta) = 1/2).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "shearjam/forces.hpp"
#include "shearjam/init.hpp"
#include "shearjam/integrator.hpp"

using namespace shearjam;

TEST(Velocities, DiskPathIsTheGeneralLoopBitForBit) {
  const std::size_t n = 300; // not a multiple of any vector width: the loops' tails too
  Particles p = make_bidisperse(n, 0.0, 1.4);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ForceField f;
  f.resize(n); // the torques stay +0 and the spine directions unset (zero), as for disks
  for (std::size_t i = 0; i < n; ++i) {
    p.y[i] = 40.0 * (u(rng) + 1.0);
    f.fx[i] = 1e-3 * u(rng);
    f.fy[i] = 1e-3 * u(rng);
  }
  ASSERT_TRUE(all_disks(p));
  const Mobility m(p);
  for (const double rate : {1e-4, 0.0, -3e-3}) {
    SCOPED_TRACE(rate);
    std::vector<double> vx(n), vy(n), w(n), gx(n), gy(n), gw(n);
    f.disks = true;
    overdamped_velocities(p, m, f, rate, vx.data(), vy.data(), w.data());
    f.disks = false; // the general loop (rods' path) on the same disks
    overdamped_velocities(p, m, f, rate, gx.data(), gy.data(), gw.data());
    EXPECT_EQ(vx, gx);
    EXPECT_EQ(vy, gy);
    EXPECT_EQ(w, gw);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(vx[i], rate * p.y[i] + f.fx[i] * (1.0 / p.area[i])) << i; // F (1/A), as Mobility
      EXPECT_EQ(w[i], -0.5 * rate) << i;
    }
  }
}

// Heun's particles keep their shapes, so it tells its force field whether they are all disks
// (known_disks) and the evaluations do not count p.a again; without it (-1) they count.
TEST(Velocities, HeunTellsItsForcesWhetherAllAreDisks) {
  for (const double alpha : {0.0, 0.01, 4.0}) {
    const Particles p = make_bidisperse(64, alpha, 1.4);
    const Heun h(0.02, 1e-4, p);
    EXPECT_EQ(h.forces().known_disks, alpha == 0.0 ? 1 : 0) << alpha;
    ForceField f;
    EXPECT_EQ(f.known_disks, -1);
    EXPECT_EQ(field_disks(f, p), alpha == 0.0) << alpha;
    f.known_disks = alpha == 0.0 ? 0 : 1; // obeyed as given, not counted
    EXPECT_EQ(field_disks(f, p), alpha != 0.0) << alpha;
  }
}
