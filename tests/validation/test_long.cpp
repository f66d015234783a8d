// Long validation (ctest label "validation", `make validation`): error bars checked against
// the scatter of independent seeds. Eight independent runs of one state point; the reported
// blocking errors must be consistent with the seed-to-seed spread of the means
// (chi^2 of the means about their weighted average within the 0.5%-99.5% band for 7 dof).
// Rods from a random start are still reorienting at strain 4: discarding only 4 biases the
// means seed by seed (measured chi^2/dof 2.8 for p, against 1.7 with discard 12), so the
// assertion uses discard 12, and discard 4 is printed for comparison.
#include <gtest/gtest.h>

#include "shearjam/simulation.hpp"
#include "shearjam/summary.hpp"

using namespace shearjam;

TEST(ErrorBars, ConsistentWithIndependentSeeds) {
  const int seeds = 8;
  std::vector<double> mp, ep, mz, ez, mp4, ep4;
  for (int seed = 1; seed <= seeds; ++seed) {
    Config c;
    c.system.N = 256;
    c.system.alpha = 1.0;
    c.system.phi = 0.84;
    c.system.seed = seed;
    c.shear.rate = 1e-3;
    System s(c);
    std::vector<Sample> samples;
    const long every = steps_for(0.01, c.shear.rate, c.integrator.dt);
    const long total = steps_for(24.0, c.shear.rate, c.integrator.dt);
    s.advance_sampled(total, every, samples);
    const auto o = steady_state_observables(samples, 4.0, c.shear.rate);
    const auto o12 = steady_state_observables(samples, 12.0, c.shear.rate);
    std::printf("seed %d: p %.6g +- %.3g (blocks %d, conv %d) | discard 12: %.6g +- %.3g (blocks %d)\n",
                seed, o["p"]["mean"].get<double>(), o["p"]["err"].get<double>(),
                o["p"]["blocks"].get<int>(), o["p"]["converged"].get<bool>() ? 1 : 0,
                o12["p"]["mean"].get<double>(), o12["p"]["err"].get<double>(),
                o12["p"]["blocks"].get<int>());
    mp4.push_back(o["p"]["mean"]);
    ep4.push_back(o["p"]["err"]);
    mp.push_back(o12["p"]["mean"]);
    ep.push_back(o12["p"]["err"]);
    mz.push_back(o12["Z"]["mean"]);
    ez.push_back(o12["Z"]["err"]);
  }
  auto chi2 = [](const std::vector<double>& m, const std::vector<double>& e) {
    double sw = 0, swm = 0;
    for (std::size_t i = 0; i < m.size(); ++i) sw += 1 / (e[i] * e[i]), swm += m[i] / (e[i] * e[i]);
    const double mean = swm / sw;
    double c = 0;
    for (std::size_t i = 0; i < m.size(); ++i) c += std::pow((m[i] - mean) / e[i], 2);
    return c;
  };
  // chi^2 quantiles for 7 dof: 0.5% -> 0.989, 99.5% -> 20.28
  const double cp = chi2(mp, ep), cz = chi2(mz, ez);
  EXPECT_GT(cp, 0.989);
  EXPECT_LT(cp, 20.28);
  EXPECT_GT(cz, 0.989);
  EXPECT_LT(cz, 20.28);
  std::printf("chi2/7 (discard 12): p %.3f  Z %.3f;  p with discard 4: %.3f\n", cp / 7, cz / 7,
              chi2(mp4, ep4) / 7);
}
