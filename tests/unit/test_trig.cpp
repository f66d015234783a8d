// The project's own sin/cos (trig.hpp) against long-double libm, at the multiples of pi/2
// where the reduction cancels, and the vectorised array version against the scalar one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "shearjam/random.hpp"
#include "shearjam/trig.hpp"

using namespace shearjam;

namespace {
// |v - exact| in units of the last place of the double nearest the exact value.
double ulps(double v, long double exact) {
  const double e = static_cast<double>(exact);
  const double ulp = std::nextafter(std::abs(e), INFINITY) - std::abs(e);
  return static_cast<double>(std::abs(static_cast<long double>(v) - exact) / ulp);
}
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
} // namespace

// Within 1.2 ulp everywhere (long double sinl/cosl are good to 2^-64, far below a double's
// ulp; the 0.2 beyond the 1 ulp of a faithful result is the polynomial's rounding, measured
// worst 1.11 over 3.2e7 arguments; without the reduction's low part dr it was 2.4), and
// mostly correctly rounded (measured: 13% of results are off by more than half an ulp).
TEST(Trig, WithinOnePointTwoUlpOfLongDouble) {
  Rng rng(11);
  for (double range : {1e-8, 1e-3, 0.7, 3.2, 30.0, 1e3, 1e5, kTrigReductionLimit}) {
    double worst = 0.0;
    int above_half = 0;
    const int n = 100000;
    for (int k = 0; k < n; ++k) {
      const double x = range * (2.0 * rng.uniform() - 1.0);
      double s, c;
      sin_cos(x, s, c);
      const double es = ulps(s, sinl(x)), ec = ulps(c, cosl(x));
      worst = std::max({worst, es, ec});
      above_half += (es > 0.5) + (ec > 0.5);
    }
    EXPECT_LE(worst, 1.2) << "range " << range;
    EXPECT_LT(above_half, 2 * n / 5) << "range " << range; // of 2n results: under 20%
  }
}

// Where x - k pi/2 cancels to a few ulps of x: the three-part pi/2 keeps the result good.
TEST(Trig, NearMultiplesOfHalfPi) {
  double worst = 0.0;
  for (int k = -300000; k <= 300000; k += 997) {
    double x = k * 1.5707963267948966;
    for (int step = 0; step < 8; ++step) {
      double s, c;
      sin_cos(x, s, c);
      worst = std::max({worst, ulps(s, sinl(x)), ulps(c, cosl(x))});
      x = std::nextafter(x, INFINITY);
    }
  }
  EXPECT_LE(worst, 1.2);
  double s, c;
  sin_cos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
}

// The array version (multiversioned, vectorised) gives the scalar version's bits; libm takes
// over beyond the reduction limit; NaN and infinity give NaN.
TEST(Trig, ArrayEqualsScalarBitForBit) {
  Rng rng(5);
  std::vector<double> th(1003), s(th.size()), c(th.size());
  for (auto& t : th) t = 200.0 * (rng.uniform() - 0.5);
  th[7] = 3.0e6;
  th[8] = -kTrigReductionLimit * 1.5;
  th[9] = NAN;
  th[10] = INFINITY;
  sin_cos_array(th.data(), s.data(), c.data(), th.size());
  for (std::size_t i = 0; i < th.size(); ++i) {
    if (i >= 7 && i <= 10) continue;
    double s1, c1;
    sin_cos(th[i], s1, c1);
    ASSERT_TRUE(same_bits(s[i], s1) && same_bits(c[i], c1)) << "angle " << th[i];
  }
  EXPECT_EQ(s[7], std::sin(th[7]));
  EXPECT_EQ(c[7], std::cos(th[7]));
  EXPECT_EQ(s[8], std::sin(th[8]));
  EXPECT_TRUE(std::isnan(s[9]) && std::isnan(c[9]));
  EXPECT_TRUE(std::isnan(s[10]) && std::isnan(c[10]));
}
