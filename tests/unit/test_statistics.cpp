// Error bars of correlated series: blocking against the exact variance of the mean of an AR(1)
// process, coverage over independent realisations, and the jackknife.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "shearjam/random.hpp"
#include "shearjam/statistics.hpp"

using namespace shearjam;

namespace {

// AR(1) with unit innovation variance, started in its stationary distribution.
std::vector<double> ar1(std::size_t n, double rho, Rng& rng) {
  std::vector<double> x(n);
  auto gauss = [&] {
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  };
  x[0] = gauss() / std::sqrt(1.0 - rho * rho);
  for (std::size_t i = 1; i < n; ++i) x[i] = rho * x[i - 1] + gauss();
  return x;
}

// Exact standard error of the mean of n stationary AR(1) samples.
double ar1_sem(std::size_t n, double rho) {
  const double var = 1.0 / (1.0 - rho * rho);
  double s = 0.0;
  for (std::size_t k = 1; k < n; ++k) s += (1.0 - double(k) / n) * std::pow(rho, double(k));
  return std::sqrt(var / n * (1.0 + 2.0 * s));
}

} // namespace

TEST(Blocking, MatchesExactErrorOfCorrelatedSeries) {
  Rng rng(17);
  for (double rho : {0.0, 0.9, 0.99}) {
    const std::size_t n = 1 << 17;
    const auto x = ar1(n, rho, rng);
    const auto e = blocked_mean(x);
    const double exact = ar1_sem(n, rho);
    EXPECT_TRUE(e.converged) << rho;
    // The blocking estimate at the plateau has relative uncertainty ~1/sqrt(2 blocks) <~ 15%.
    EXPECT_NEAR(e.err / exact, 1.0, 0.3) << "rho=" << rho;
  }
}

TEST(Blocking, CoverageOverIndependentRealisations) {
  // The true mean is 0: |mean| < err should hold ~68% of the time if errors are honest.
  Rng rng(23);
  int inside = 0, total = 300;
  for (int k = 0; k < total; ++k) {
    const auto x = ar1(1 << 13, 0.95, rng);
    const auto e = blocked_mean(x);
    inside += std::abs(e.mean) < e.err;
  }
  const double frac = double(inside) / total;
  EXPECT_GT(frac, 0.58);
  EXPECT_LT(frac, 0.78);
}

TEST(Blocking, ShortSeriesIsFlaggedNotConverged) {
  Rng rng(29);
  const auto x = ar1(64, 0.999, rng); // far shorter than the correlation time
  EXPECT_FALSE(blocked_mean(x).converged);
}

TEST(Jackknife, LinearFunctionEqualsBlockedError) {
  Rng rng(31);
  const auto x = ar1(1 << 12, 0.5, rng);
  const std::size_t bs = 16;
  const auto j = jackknife({x}, bs, [](const std::vector<double>& m) { return 2.0 * m[0] + 1.0; });
  // Direct standard error of the block means.
  const std::size_t nb = x.size() / bs;
  std::vector<double> bm(nb, 0.0);
  double mean = 0.0;
  for (std::size_t b = 0; b < nb; ++b) {
    for (std::size_t i = 0; i < bs; ++i) bm[b] += x[b * bs + i] / bs;
    mean += bm[b] / nb;
  }
  double var = 0.0;
  for (double v : bm) var += (v - mean) * (v - mean);
  const double sem = std::sqrt(var / (nb * (nb - 1.0)));
  EXPECT_NEAR(j.err, 2.0 * sem, 1e-12);
  EXPECT_NEAR(j.mean, 2.0 * mean + 1.0, 1e-12);
}
