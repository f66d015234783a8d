// Lees-Edwards box: minimum image against a brute-force search over the image lattice, the
// offset reduction, and wrapping.
#include <gtest/gtest.h>

#include "shearjam/box.hpp"
#include "shearjam/random.hpp"

using namespace shearjam;

TEST(Box, MinimumImageMatchesLatticeSearch) {
  Rng rng(3);
  for (int k = 0; k < 20000; ++k) {
    Box b{10.0, rng.uniform() - 0.5};
    double dx = 40.0 * (rng.uniform() - 0.5), dy = 40.0 * (rng.uniform() - 0.5);
    double bx = 0, by = 0, b2 = INFINITY;
    for (int n2 = -4; n2 <= 4; ++n2)
      for (int n1 = -6; n1 <= 6; ++n1) {
        const double x = dx + n1 * b.L + n2 * b.gamma * b.L, y = dy + n2 * b.L;
        if (x * x + y * y < b2) b2 = x * x + y * y, bx = x, by = y;
      }
    double mx = dx, my = dy;
    b.minimum_image(mx, my);
    // Exact whenever the true minimum image is shorter than L/2.
    if (b2 < 0.25 * b.L * b.L) {
      EXPECT_NEAR(mx, bx, 1e-12);
      EXPECT_NEAR(my, by, 1e-12);
    }
    // The rounding used agrees with nearbyint.
    const double q = 1e3 * (rng.uniform() - 0.5);
    EXPECT_EQ(Box::round_nearest(q), std::nearbyint(q));
  }
}

TEST(Box, RoundNearestTiesToEven) {
  for (double v : {0.5, 1.5, 2.5, -0.5, -1.5, 0.49999999999999994, 1e15 + 0.5, -3.0})
    EXPECT_EQ(Box::round_nearest(v), std::nearbyint(v)) << v;
}

TEST(Box, LeesEdwardsOffsetInHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(lees_edwards_offset(0.0), 0.0);
  EXPECT_DOUBLE_EQ(lees_edwards_offset(0.5), 0.5);   // upper bound included
  EXPECT_DOUBLE_EQ(lees_edwards_offset(0.75), -0.25); // reset by Lx/Ly = 1
  EXPECT_NEAR(lees_edwards_offset(150.3), 0.3, 1e-12);
  for (double g = 0.0; g < 200.0; g += 0.0137) {
    const double o = lees_edwards_offset(g);
    EXPECT_GT(o, -0.5);
    EXPECT_LE(o, 0.5);
    EXPECT_NEAR(std::remainder(g - o, 1.0), 0.0, 1e-9);
  }
}

TEST(Box, WrapIsALatticeShift) {
  Rng rng(9);
  for (int k = 0; k < 5000; ++k) {
    Box b{7.0, rng.uniform() - 0.5};
    double x = 30 * (rng.uniform() - 0.5), y = 30 * (rng.uniform() - 0.5);
    const double x0 = x, y0 = y;
    const Box::Shift s = b.wrap(x, y);
    ASSERT_GE(y, 0.0);
    ASSERT_LT(y, b.L);
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, b.L);
    EXPECT_NEAR(x, x0 - s.ny * b.gamma * b.L - s.nx * b.L, 1e-12);
    EXPECT_NEAR(y, y0 - s.ny * b.L, 1e-12);
  }
  Box b{5.0, 0.3};
  double x = 1.0, y = -1e-17; // round-off at the edge stays in the half-open cell
  b.wrap(x, y);
  EXPECT_LT(y, b.L);
}

// The build must not contract a*b + c into a fused multiply-add, even in code compiled for
// AVX2/FMA machines (the multiversioned pair loops): otherwise results would depend on the
// node a run executes on, and checkpoints could not be resumed bit for bit elsewhere.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target("arch=x86-64-v3"), noinline)) static double mul_add_v3(double a, double b,
                                                                             double c) {
  return a * b + c;
}
TEST(Build, NoFusedMultiplyAddContraction) {
  volatile double a = 1.0 + 0x1p-30, b = 1.0 - 0x1p-30, c = -1.0;
  // Exact a*b = 1 - 2^-60 rounds to 1, so unfused gives 0 and fused gives -2^-60.
  EXPECT_EQ(mul_add_v3(a, b, c), 0.0);
}
#endif
