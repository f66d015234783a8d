// Lees-Edwards box: minimum image against a brute-force search over the image lattice, the
// offset reduction, and wrapping.
#include <gtest/gtest.h>

#include "shearjam/box.hpp"
#include "shearjam/random.hpp"

using namespace shearjam;

// Square boxes with any offset, and the rectangles of pure shear (no offset: Lx up to 8 Ly).
TEST(Box, MinimumImageMatchesLatticeSearch) {
  Rng rng(3);
  int checked_rect = 0;
  for (int k = 0; k < 20000; ++k) {
    const bool rect = k % 2 == 1;
    const double stretch = std::exp(2.0 * rng.uniform()); // Lx / L0 in [1, e^2]
    Box b = rect ? Box(10.0 * stretch, 10.0 / stretch, 0.0) : Box::square(10.0, rng.uniform() - 0.5);
    double dx = 4.0 * b.Lx * (rng.uniform() - 0.5), dy = 4.0 * b.Ly * (rng.uniform() - 0.5);
    double bx = 0, by = 0, b2 = INFINITY;
    for (int n2 = -4; n2 <= 4; ++n2)
      for (int n1 = -6; n1 <= 6; ++n1) {
        const double x = dx + n1 * b.Lx + n2 * b.gamma * b.Ly, y = dy + n2 * b.Ly;
        if (x * x + y * y < b2) b2 = x * x + y * y, bx = x, by = y;
      }
    double mx = dx, my = dy;
    b.minimum_image(mx, my);
    // Exact whenever the true minimum image is shorter than half the shorter side.
    if (b2 < 0.25 * b.min_side() * b.min_side()) {
      checked_rect += rect;
      EXPECT_NEAR(mx, bx, 1e-12);
      EXPECT_NEAR(my, by, 1e-12);
    }
    // The rounding used agrees with nearbyint.
    const double q = 1e3 * (rng.uniform() - 0.5);
    EXPECT_EQ(Box::round_nearest(q), std::nearbyint(q));
  }
  EXPECT_GT(checked_rect, 500); // the rectangles were exercised
}

// A square box's constants give the same operations as before rectangles existed (the bits of
// every square run): Ly = Lx, gL = gamma L.
TEST(Box, SquareImageIsTheOldOne) {
  const Box b = Box::square(12.5, 0.3);
  const ImageBox im = b.image();
  EXPECT_EQ(im.Lx, im.Ly);
  EXPECT_EQ(im.inv_Lx, 1.0 / 12.5);
  EXPECT_EQ(im.gL, 0.3 * 12.5);
  EXPECT_EQ(b.area(), 12.5 * 12.5);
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
    Box b = k % 2 ? Box(11.0, 3.0, 0.0) : Box::square(7.0, rng.uniform() - 0.5);
    double x = 30 * (rng.uniform() - 0.5), y = 30 * (rng.uniform() - 0.5);
    const double x0 = x, y0 = y;
    const Box::Shift s = b.wrap(x, y);
    ASSERT_GE(y, 0.0);
    ASSERT_LT(y, b.Ly);
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, b.Lx);
    EXPECT_NEAR(x, x0 - s.ny * b.gamma * b.Ly - s.nx * b.Lx, 1e-12);
    EXPECT_NEAR(y, y0 - s.ny * b.Ly, 1e-12);
  }
  Box b = Box::square(5.0, 0.3);
  double x = 1.0, y = -1e-17; // round-off at the edge stays in the half-open cell
  b.wrap(x, y);
  EXPECT_LT(y, b.Ly);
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
