// Validation 7, 8, 10: whole-dynamics checks on small systems.
#include <gtest/gtest.h>

#include <numeric>
#include <set>

#include "sheared_state.hpp"
#include "shearjam/summary.hpp"

using namespace shearjam;

namespace {

std::vector<double> state_after(const System& start, double dt, double time) {
  System s = start;
  s.config.integrator.dt = dt;
  s.heun = Heun(dt, s.config.shear.rate, s.particles);
  // Continue from the same strain (the Lees-Edwards offset must not jump under the particles).
  s.step = std::llround(start.strain() / (s.config.shear.rate * dt));
  s.nlist.invalidate();
  const long n = std::lround(time / dt);
  for (long k = 0; k < n; ++k) s.advance(nullptr);
  std::vector<double> v;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    // unwrap against the start so a wrap does not count as an error
    double dx = s.particles.x[i] - start.particles.x[i], dy = s.particles.y[i] - start.particles.y[i];
    s.box.minimum_image(dx, dy);
    v.insert(v.end(), {dx, dy, s.particles.theta[i]});
  }
  return v;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

} // namespace

// Heun is second order for a smooth right-hand side. For disks the force is smooth while the
// contact network is fixed (it has a kink where a contact opens or closes, whose position on
// the step grid makes the error jump about), so the order is measured over a window in which
// the reference run keeps the same contacts, by a least-squares slope over four step sizes.
// For rods the elastic force jumps in direction whenever the closest pair of spine points moves
// from one tip to another (the energy is a minimum of smooth functions); near-parallel
// side-side contacts chatter between their two tips at the step frequency, so the right-hand
// side is discontinuous and Heun is limited to first order. For rods we assert convergence.
namespace {
std::set<std::pair<int, int>> contact_set(const System& s) {
  System c = s;
  ForceField f;
  f.resize(c.particles.size());
  ForceTotals t;
  std::vector<ContactRecord> rec;
  c.box.gamma = lees_edwards_offset(c.strain());
  c.nlist.invalidate();
  c.nlist.update(c.particles, c.box, c.strain());
  compute_forces(c.particles, c.box, c.nlist, f, t, true, &rec);
  std::set<std::pair<int, int>> out;
  for (const auto& r : rec) out.insert({r.i, r.j});
  return out;
}
} // namespace

class HeunOrder : public ::testing::TestWithParam<std::tuple<double, double, double>> {};

TEST_P(HeunOrder, GlobalError) {
  const auto [alpha, phi, T] = GetParam();
  System s0 = testing_support::sheared(64, alpha, phi, 1e-3, 30000); // strain 0.6: relaxed
  const double ref_dt = 0.02 / 256;
  const auto ref = state_after(s0, ref_dt, T);
  std::vector<double> dts = {0.02, 0.01, 0.005, 0.0025}, errs;
  for (double dt : dts) errs.push_back(max_diff(state_after(s0, dt, T), ref));
  ASSERT_GT(errs.back(), 1e-14); // the test must not be trivially passing
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < dts.size(); ++k) {
    const double x = std::log(dts[k]), y = std::log(errs[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double n = static_cast<double>(dts.size());
  const double order = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::printf("alpha %g: errors %.3e %.3e %.3e %.3e, fitted order %.3f\n", alpha, errs[0],
              errs[1], errs[2], errs[3], order);
  if (alpha == 0.0) {
    // The window must not open or close contacts (checked on the reference end state).
    System end = s0;
    end.heun = Heun(ref_dt, end.config.shear.rate, end.particles);
    end.step = std::llround(s0.strain() / (end.config.shear.rate * ref_dt));
    end.nlist.invalidate();
    for (long k = 0; k < std::lround(T / ref_dt); ++k) end.advance(nullptr);
    ASSERT_EQ(contact_set(s0), contact_set(end)) << "window too long: contacts changed";
    EXPECT_NEAR(order, 2.0, 0.2);
  } else {
    EXPECT_LT(errs.back(), errs.front());
  }
}

INSTANTIATE_TEST_SUITE_P(Systems, HeunOrder,
                         ::testing::Values(std::tuple{0.0, 0.86, 1.0}, std::tuple{0.0, 0.90, 0.4},
                                           std::tuple{1.0, 0.86, 0.5}, std::tuple{4.0, 0.90, 0.5}));

TEST(SteadyState, StressSymmetricAndForcesSumToZeroEveryStep) {
  for (double alpha : {0.0, 0.5, 4.0}) {
    System s = testing_support::sheared(128, alpha, alpha == 0.0 ? 0.84 : 0.88, 1e-3, 2000);
    double worst_sym = 0.0, worst_sum = 0.0;
    for (int k = 0; k < 500; ++k) {
      Sample smp;
      s.advance(&smp);
      const double pxy = smp.p_el[1] + smp.p_dis[1], pyx = smp.p_el[2] + smp.p_dis[2];
      const double scale = std::abs(smp.p_el[0]) + std::abs(smp.p_el[3]);
      worst_sym = std::max(worst_sym, std::abs(pxy - pyx) / scale);
      const auto& f = s.heun.forces();
      double fmax = 0.0, sx = 0.0, sy = 0.0;
      for (std::size_t i = 0; i < f.fx.size(); ++i) {
        fmax = std::max(fmax, std::abs(f.fx[i]));
        sx += f.fx[i];
        sy += f.fy[i];
      }
      worst_sum = std::max({worst_sum, std::abs(sx) / fmax, std::abs(sy) / fmax});
    }
    // Each is zero analytically; what remains is round-off summed over ~N terms.
    EXPECT_LT(worst_sym, 1e-12) << "alpha " << alpha;
    EXPECT_LT(worst_sum, 1e-12) << "alpha " << alpha;
  }
}

TEST(SteadyState, DiluteLimitThetaMinusIs45Degrees) {
  // Paper Sec. III A 1: at small phi the stress is the isolated-particle drag stress, whose
  // averaged diagonal vanishes, so theta_- -> 45 degrees.
  Config c;
  c.system.N = 64;
  c.system.alpha = 1.0;
  c.system.phi = 0.02;
  c.shear.rate = 1e-2;
  System s(c);
  std::vector<Sample> samples;
  const long every = 50, steps = 200000; // strain 40, a sample each 0.01
  s.advance_sampled(steps, every, samples);
  const auto obs = steady_state_observables(samples, 2.0, c.shear.rate);
  const double th = obs["theta_minus_deg"]["mean"], err = obs["theta_minus_deg"]["err"];
  EXPECT_NEAR(th, 45.0, std::max(1.0, 3 * err)) << "err " << err;
  // Rare collisions barely perturb the isolated-particle rotation rate sqrt(1 - e^2)/2.
  const double e = s.particles.dI[0] / s.particles.I[0];
  EXPECT_NEAR(obs["rotation_rate"]["mean"].get<double>(), std::sqrt(1 - e * e) / 2, 0.03);
}
