// Oscillatory shear (shear.protocol = "oscillatory"): the harmonic analysis is exact on known
// signals; a dilute suspension of disks is Newtonian with the closed-form viscosity of an
// isolated rigid disk; a jammed packing at small amplitude and low frequency is a solid
// (G' > G''); extending a finished run by cycles equals running the longer one from the start.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "shearjam/oscillatory.hpp"
#include "shearjam/particles.hpp"
#include "shearjam/run.hpp"
#include "tmp_dir.hpp"

using namespace shearjam;
using testing_support::TmpDir;

namespace {

Config oscillatory(long N, double alpha, double phi, double amplitude, double period, long cycles,
                   long discard) {
  Config c;
  c.system.N = N;
  c.system.alpha = alpha;
  c.system.phi = phi;
  c.shear.protocol = "oscillatory";
  c.shear.amplitude = amplitude;
  c.shear.period = period;
  c.shear.cycles = cycles;
  c.shear.discard_cycles = discard;
  c.shear.samples_per_cycle = 50;
  validate(c);
  return c;
}

nlohmann::json run_in(const Config& c, const std::string& dir, bool resume = false) {
  RunOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.resume = resume;
  return run(c, o).summary;
}

} // namespace

TEST(Harmonic, RecoversTheCoefficientsOfAKnownSignal) {
  // y = 0.3 sin + 0.7 cos + 0.05 sin 3 - 0.02 cos 5 at the schedule's phases 2 pi (m+1)/M
  const std::size_t M = 50;
  std::vector<double> y(M);
  for (std::size_t m = 0; m < M; ++m) {
    const double ph = 2.0 * std::numbers::pi * static_cast<double>(m + 1) / static_cast<double>(M);
    y[m] = 0.3 * std::sin(ph) + 0.7 * std::cos(ph) + 0.05 * std::sin(3 * ph) -
           0.02 * std::cos(5 * ph) + 1.5; // a constant offset enters no harmonic
  }
  const Harmonic h1 = harmonic(y.data(), M, 1), h3 = harmonic(y.data(), M, 3),
                 h5 = harmonic(y.data(), M, 5), h2 = harmonic(y.data(), M, 2);
  EXPECT_NEAR(h1.a, 0.3, 1e-14);
  EXPECT_NEAR(h1.b, 0.7, 1e-14);
  EXPECT_NEAR(h3.a, 0.05, 1e-14);
  EXPECT_NEAR(h3.b, 0.0, 1e-14);
  EXPECT_NEAR(h5.b, -0.02, 1e-14);
  EXPECT_NEAR(h2.a, 0.0, 1e-14);
  EXPECT_NEAR(h2.b, 0.0, 1e-14);
}

// Isolated rigid disks follow the host (velocity rate y, spin -rate/2); the drag on the strain
// part of the flow gives sigma_xy = eta0 rate with eta0 = sum_i int dx^2 dA / (2 L^2) =
// sum_i pi R_i^4 / (8 L^2), so sigma_xy(t) = eta0 gamma0 omega cos(omega t): G' = 0,
// G'' = eta0 omega, no higher harmonics - to round-off, since nothing touches.
TEST(Oscillatory, DiluteDisksAreNewtonianWithTheClosedFormViscosity) {
  TmpDir d;
  const Config c = oscillatory(16, 0.0, 0.02, 0.1, 100.0, 3, 1);
  const auto s = run_in(c, d.file("run"));
  ASSERT_EQ(s["observables"]["Z"]["mean"].get<double>(), 0.0) << "a contact: not dilute";
  const Particles p = make_bidisperse(16, 0.0, 1.4);
  const double L = box_length_for(p, 0.02);
  double eta0 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) eta0 += std::numbers::pi * std::pow(p.R[i], 4);
  eta0 /= 8.0 * L * L;
  const auto& w = s["oscillatory"];
  const double omega = 2.0 * std::numbers::pi / 100.0;
  EXPECT_EQ(w["G_double_prime"]["cycles"].get<int>(), 2);
  EXPECT_NEAR(w["G_double_prime"]["mean"].get<double>(), eta0 * omega, 1e-9 * eta0 * omega);
  EXPECT_NEAR(w["G_prime"]["mean"].get<double>(), 0.0, 1e-9 * eta0 * omega);
  EXPECT_LT(w["I3_over_I1"]["mean"].get<double>(), 1e-9);
  EXPECT_EQ(s["cycles"]["samples"].get<int>(), 100);
}

// Disks at phi = 0.88 (jammed; phi_J ~ 0.84) at amplitude 0.01 and a period of 2000 t0:
// measured G' = 0.0511 +- 0.0001, G'' = 0.0073 +- 0.0001 (N = 64, seed 1). The test asks only
// for a solid: G' above 3 G''.
TEST(Oscillatory, AJammedPackingIsASolid) {
  TmpDir d;
  const auto s = run_in(oscillatory(64, 0.0, 0.88, 0.01, 2000.0, 3, 1), d.file("run"));
  const auto& w = s["oscillatory"];
  const double gp = w["G_prime"]["mean"].get<double>(),
               gpp = w["G_double_prime"]["mean"].get<double>();
  EXPECT_GT(gpp, 0.0);
  EXPECT_GT(gp, 3.0 * gpp);
}

TEST(Oscillatory, ExtendingByCyclesEqualsTheLongerRun) {
  TmpDir d;
  const Config c3 = oscillatory(32, 1.0, 0.8, 0.05, 20.0, 3, 1);
  Config c2 = c3;
  c2.shear.cycles = 2;
  run_in(c2, d.file("ext"));
  auto a = run_in(c3, d.file("ext"), true);
  auto b = run_in(c3, d.file("straight"));
  a.erase("performance");
  b.erase("performance");
  EXPECT_EQ(a, b);
  EXPECT_EQ(testing_support::slurp(d.file("ext/final.gsd")),
            testing_support::slurp(d.file("straight/final.gsd")));
}
