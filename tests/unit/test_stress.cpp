// Validation 3: the elastic stress (Eq. 20) equals minus the derivative of the total elastic
// energy with respect to an affine deformation of the whole periodic configuration,
//   p_el[b][a] = -(1/L^2) dU/d eps_ab,   r -> (1 + eps) r for centres and box vectors,
// with orientations held fixed. Pairs are found with an independent all-images search, and
// configurations are chosen to contain pairs across the Lees-Edwards boundary.
#include <gtest/gtest.h>

#include "reference.hpp"
#include "sheared_state.hpp"
#include "shearjam/observables.hpp"

using namespace shearjam;

namespace {

double deformed_energy(const Particles& p, const std::vector<std::pair<int, int>>& pairs,
                       const std::vector<Vec2>& d, const double eps[4]) {
  double u = 0.0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [i, j] = pairs[k];
    const Vec2 dd{d[k].x + eps[0] * d[k].x + eps[1] * d[k].y,
                  d[k].y + eps[2] * d[k].x + eps[3] * d[k].y};
    u += pair_force(dd, {std::cos(p.theta[i]), std::sin(p.theta[i])}, p.a[i], p.R[i],
                    {std::cos(p.theta[j]), std::sin(p.theta[j])}, p.a[j], p.R[j])
             .energy;
  }
  return u;
}

} // namespace

class StressVsEnergy : public ::testing::TestWithParam<double> {};

TEST_P(StressVsEnergy, AffineDerivative) {
  const double alpha = GetParam();
  const double phi = alpha == 0.0 ? 0.86 : 0.90;
  System s = testing_support::sheared(128, alpha, phi, 1e-3, 600, 0.31);
  ASSERT_GT(std::abs(s.box.gamma), 0.1);
  Sample smp;
  s.sample_now(smp);

  // Pair list with every pair within reach at its closest image (plus a margin so pairs that
  // come into contact under the deformation are kept).
  const Particles& p = s.particles;
  std::vector<std::pair<int, int>> pairs;
  std::vector<Vec2> d;
  int across = 0;
  for (int i = 0; i < int(p.size()); ++i)
    for (int j = i + 1; j < int(p.size()); ++j) {
      int ny = 0;
      const Vec2 v = ref::image_separation(p, s.box, i, j, &ny);
      if (std::hypot(v.x, v.y) < p.a[i] + p.a[j] + p.R[i] + p.R[j] + 0.1) {
        pairs.push_back({i, j});
        d.push_back(v);
        across += ny != 0;
      }
    }
  ASSERT_GT(across, 3) << "configuration must test pairs across the Lees-Edwards boundary";
  const double L2 = s.box.Lx * s.box.Lx;
  const double h = 1e-6;
  double pmax = 0.0;
  for (double v : smp.p_el) pmax = std::max(pmax, std::abs(v));
  ASSERT_GT(pmax, 1e-5);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      double ep[4] = {0, 0, 0, 0}, em[4] = {0, 0, 0, 0};
      ep[2 * a + b] = h;
      em[2 * a + b] = -h;
      const double dU = (deformed_energy(p, pairs, d, ep) - deformed_energy(p, pairs, d, em)) / (2 * h);
      // Central difference: error ~h^2 |U'''| + 1e-16 |U| / h, far below 1e-7 of the stress.
      EXPECT_NEAR(smp.p_el[2 * b + a], -dU / L2, 1e-7 * pmax) << "component " << b << a;
    }
}

INSTANTIATE_TEST_SUITE_P(Alphas, StressVsEnergy, ::testing::Values(0.0, 0.25, 4.0));
