// Pure shear (flow.hpp PureShear: extension along x, compression along y, the box deforming with
// the host): the neighbour list against the O(N^2) reference while the box turns rectangular,
// resume bit for bit, the box and its limit, and what a dense packing does under it (the
// isolated-particle closed forms are in validation/test_isolated.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string_view>

#include "reference.hpp"
#include "shearjam/checkpoint.hpp"
#include "shearjam/observable_table.hpp"
#include "shearjam/simulation.hpp"
#include "step_vs_reference.hpp"

using namespace shearjam;

namespace {

Config pure_config(long N, double alpha, double phi, double rate, double strain) {
  Config c;
  c.system.N = N;
  c.system.alpha = alpha;
  c.system.phi = phi;
  c.shear.protocol = "pure";
  c.shear.rate = rate;
  c.shear.strain = strain;
  c.shear.discard = 0.0;
  validate(c);
  return c;
}

} // namespace

// At every 10th of 500 fast steps (eps_dot = 0.05: Hencky strain 0.5, the box 1.65 x 0.61 of its
// start) the listed contacts are exactly the O(N^2) reference's and the forces agree to 1e-10
// of the largest. (Here the rods' turning and the non-affine motion trigger most rebuilds; the
// affine term alone is tested below.)
class PureShearVsAllPairs : public ::testing::TestWithParam<double> {};

TEST_P(PureShearVsAllPairs, ManySteps) {
  const double alpha = GetParam(), rate = 0.05;
  System s(pure_config(256, alpha, 0.45, rate, 1.0));
  const double L0 = s.box.Lx;
  int checks = 0;
  const std::int64_t steps = 500;
  for (std::int64_t k = 0; k <= steps; ++k) {
    s.heun.begin(s.particles, s.box, s.nlist, k);
    if (k % 10 == 0) {
      testing_support::expect_step_matches_reference(s.particles, s.box, s.nlist, s.heun, k);
      if (::testing::Test::HasFatalFailure()) return;
      ++checks;
    }
    s.heun.finish(s.particles, s.box, s.nlist, k);
  }
  EXPECT_EQ(checks, 51);
  const double h = rate * 0.02 * static_cast<double>(steps + 1);
  EXPECT_NEAR(s.box.Lx, L0 * std::exp(h), 1e-12 * s.box.Lx);
  EXPECT_NEAR(s.box.Ly, L0 * std::exp(-h), 1e-12 * s.box.Ly);
  EXPECT_NEAR(s.box.area(), L0 * L0, 1e-12 * L0 * L0);
  EXPECT_EQ(s.box.gamma, 0.0);
  EXPECT_GT(s.nlist.builds(), 2u);
  EXPECT_LT(s.nlist.builds(), static_cast<std::uint64_t>(steps)); // reused between rebuilds
}

INSTANTIATE_TEST_SUITE_P(Alphas, PureShearVsAllPairs, ::testing::Values(0.0, 1.0, 4.0));

// The affine deformation alone: a configuration carried with the box (positions scaled by
// lambda_x, lambda_y, nothing else moving, so eps_i = 0) through Hencky strain 1.2 in steps of
// 4e-3 (for alpha = 4 the box ends 19 wide in y, under 3 list ranges: the cell list's one-row
// mode). Only the shrink term of scaled_test can trigger the rebuilds; at every step every
// contact of the reference is in the list (without the term the list is never rebuilt and
// misses contacts: checked).
TEST(PureShear, AffineDeformationAloneTriggersRebuilds) {
  for (double alpha : {0.0, 4.0}) {
    System s(pure_config(256, alpha, 0.45, 1e-3, 1.3));
    const double L0 = s.box.Lx, h = 4e-3;
    s.nlist.build(s.particles, s.box, 0.0);
    const auto builds0 = s.nlist.builds();
    std::size_t most = 0;
    for (int k = 1; k <= 300; ++k) {
      const Box prev = s.box;
      s.box.Lx = L0 * std::exp(h * k);
      s.box.Ly = L0 * std::exp(-h * k);
      for (std::size_t i = 0; i < s.particles.size(); ++i) {
        s.particles.x[i] *= s.box.Lx / prev.Lx;
        s.particles.y[i] *= s.box.Ly / prev.Ly;
      }
      s.nlist.update(s.particles, s.box, 0.0);
      // Every touching pair of the reference is listed. (Nothing pushes the spines apart here,
      // so some come to cross: the reference counts them, the force loops report a blow-up.)
      std::set<std::pair<int, int>> listed;
      for (std::size_t i = 0; i < s.particles.size(); ++i)
        for (auto q = s.nlist.start()[i]; q < s.nlist.start()[i + 1]; ++q)
          ASSERT_TRUE(listed.insert({static_cast<int>(i), s.nlist.nbr()[q]}).second)
              << "pair listed twice, step " << k;
      const ref::AllPairs r = ref::all_pairs(s.particles, s.box);
      for (const auto& [ij, type] : r.contacts)
        ASSERT_TRUE(listed.count(ij)) << "alpha " << alpha << " step " << k << " pair " << ij.first
                                      << "-" << ij.second << " not listed";
      most = std::max(most, r.contacts.size());
    }
    EXPECT_GT(most, 0u);
    EXPECT_GT(s.nlist.builds() - builds0, 2u) << "alpha " << alpha;
    if (alpha == 4.0) {
      EXPECT_LT(s.box.Ly, 3.0 * s.nlist.list_range(s.particles));
    }
  }
}

// A pure-shear run continued from a checkpoint is the same run, bit for bit: the box comes from
// the step count and the origin in the file, the list from its recorded build box.
TEST(PureShear, ContinuationIsBitForBit) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "shearjam-pure-ckpt.bin").string();
  System a(pure_config(128, 2.0, 0.80, 2e-3, 1.0));
  for (int k = 0; k < 2000; ++k) a.advance(nullptr);
  save_checkpoint(path, a.state());
  const auto builds0 = a.nlist.builds();
  for (int k = 0; k < 4000; ++k) a.advance(nullptr);
  System b(a.config, load_checkpoint(path));
  for (int k = 0; k < 4000; ++k) b.advance(nullptr);
  EXPECT_GT(a.nlist.builds(), builds0 + 1); // rebuilds inside the window
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.y, b.particles.y);
  EXPECT_EQ(a.particles.theta, b.particles.theta);
  EXPECT_EQ(a.box.Lx, b.box.Lx);
  EXPECT_EQ(a.box.Ly, b.box.Ly);
  EXPECT_EQ(a.nlist.builds(), b.nlist.builds());
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".prev");
}

// The Hencky strain is bounded by the box: its y side L exp(-strain) must exceed twice the
// interaction range; the error names the key and the bound.
TEST(PureShear, StrainBeyondTheBoxIsRefused) {
  Config c = pure_config(256, 4.0, 0.9, 1e-3, 5.0);
  try {
    System s(c);
    FAIL() << "accepted a Hencky strain of 5";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("shear.strain = 5"), std::string::npos) << w;
    EXPECT_NE(w.find("allowed: strain < ln(L / 2 range) = "), std::string::npos) << w;
  }
  c.shear.strain = 0.5;
  EXPECT_NO_THROW(System{c});
}

// Dense rods under pure shear (alpha = 2, phi = 0.80, N = 256, eps_dot = 1e-3, Hencky strain
// 1.2 from a random start): the spines turn onto the extension axis (theta2 near 0, S2 rising
// well above the random start's), and the least compressive stress direction is the extension
// axis (theta_- near 0), as for an affine continuum. Bounds generous: the averages are over the
// last 0.6 of strain of one run (seen: theta_- -1.1 deg, theta2 -1.6 deg, S2 0.75 from 0.09,
// p = 5.4e-3; simple shear at the same |D|, rate 2e-3, gives mu 0.52 against 0.53 here).
TEST(PureShear, DenseRodsAlignWithTheExtensionAxis) {
  System s(pure_config(256, 2.0, 0.80, 1e-3, 1.2));
  std::vector<Sample> samples;
  const std::int64_t total = steps_for(1.2, 1e-3, 0.02), every = steps_for(0.01, 1e-3, 0.02);
  s.advance_sampled(total, every, samples);
  const auto& t = observable_table();
  auto row = [&](const char* name) -> const ObservableRow& {
    for (const auto& r : t)
      if (std::string_view(r.name) == name) return r; // the text: literals need not be merged
    throw std::logic_error(name);
  };
  double c = 0, sn = 0, pt[4] = {0, 0, 0, 0};
  int n = 0;
  for (const auto& smp : samples) {
    if (smp.strain <= 0.6) continue;
    c += smp.nematic_c;
    sn += smp.nematic_s;
    for (int k = 0; k < 4; ++k) pt[k] += smp.p_el[k] + smp.p_dis[k];
    ++n;
  }
  ASSERT_GT(n, 50);
  for (double& v : pt) v /= n;
  const StressDerived d = derive_stress(pt, 1e-3);
  std::printf("pure shear: theta_- %.3f deg, theta2 %.3f deg, S2 %.3f (start %.3f), p %.4g\n",
              d.theta_minus_deg, nematic_theta2_deg(c, sn), nematic_S2(c / n, sn / n),
              observable_value(row("S2"), samples.front(), 1e-3), d.p);
  EXPECT_LT(std::abs(d.theta_minus_deg), 5.0) << d.theta_minus_deg;
  EXPECT_GT(d.p, 0.0);
  EXPECT_LT(std::abs(nematic_theta2_deg(c, sn)), 10.0);
  EXPECT_GT(nematic_S2(c / n, sn / n), 0.3);
  EXPECT_LT(observable_value(row("S2"), samples.front(), 1e-3), 0.25); // the random start's
}
