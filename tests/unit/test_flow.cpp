// The flows of flow.hpp: steady shear keeps the engine's strain expression bit for bit;
// oscillatory shear is gamma0 sin(omega t) with rate its derivative, periodic in whole cycles
// to round-off however many cycles have passed (the phase is reduced before the sine).
#include <gtest/gtest.h>

#include <cmath>

#include "shearjam/flow.hpp"

using namespace shearjam;

TEST(Flow, SteadyIsTheEnginesStrain) {
  const Flow f = SteadyShear{3e-5};
  for (std::int64_t n : {0LL, 1LL, 12345LL, 987654321LL}) {
    EXPECT_EQ(flow_strain(f, n, 0.02), static_cast<double>(n) * 3e-5 * 0.02);
    EXPECT_EQ(flow_rate(f, n, 0.02), 3e-5);
  }
}

TEST(Flow, OscillatoryClosedFormAndPeriodicity) {
  const double g0 = 0.3, T = 500.0, dt = 0.02, w = 2 * M_PI / T;
  const Flow f = OscillatoryShear{g0, T};
  for (std::int64_t n : {0LL, 1LL, 777LL, 12500LL, 20001LL}) {
    const double t = static_cast<double>(n) * dt;
    EXPECT_NEAR(flow_strain(f, n, dt), g0 * std::sin(w * t), 1e-15);
    EXPECT_NEAR(flow_rate(f, n, dt), g0 * w * std::cos(w * t), 1e-17);
  }
  // rate = d gamma / dt: central difference over one step, error (dt^2/6) g0 w^3 = 4e-11
  const std::int64_t n = 4321;
  EXPECT_NEAR((flow_strain(f, n + 1, dt) - flow_strain(f, n - 1, dt)) / (2 * dt), flow_rate(f, n, dt), 1e-10);
  // 10^6 cycles later the same phase (T / dt = 25000 steps per cycle) gives the same strain
  const std::int64_t cycles = 1'000'000, per = 25'000;
  EXPECT_NEAR(flow_strain(f, n + cycles * per, dt), flow_strain(f, n, dt), 1e-9);
}

// Isotropic compression: Hencky strain rate t, box side exp(-rate t) from the step count, no
// Lees-Edwards strain; the flow is not a shear.
TEST(Flow, CompressionBoxAndStrain) {
  const Flow f = IsotropicCompression{2e-4};
  EXPECT_FALSE(flow_is_shear(f));
  EXPECT_TRUE(flow_is_shear(Flow{SteadyShear{1e-4}}));
  EXPECT_TRUE(flow_is_shear(Flow{OscillatoryShear{0.1, 100.0}}));
  for (std::int64_t n : {0LL, 1LL, 5000LL, 123456LL}) {
    const double t = static_cast<double>(n) * 0.02;
    EXPECT_EQ(flow_strain(f, n, 0.02), static_cast<double>(n) * 2e-4 * 0.02);
    EXPECT_EQ(flow_shear_strain(f, n, 0.02), 0.0);
    EXPECT_NEAR(flow_box_scale(f, n, 0.02).x, std::exp(-2e-4 * t), 1e-15);
    EXPECT_EQ(flow_box_scale(f, n, 0.02).y, flow_box_scale(f, n, 0.02).x);
    EXPECT_EQ(flow_rate(f, n, 0.02), 2e-4);
  }
  EXPECT_FALSE(flow_samples(f));
  EXPECT_EQ(flow_box_scale(Flow{SteadyShear{1e-4}}, 1000, 0.02).x, 1.0);
  EXPECT_EQ(flow_box_scale(Flow{SteadyShear{1e-4}}, 1000, 0.02).y, 1.0);
  EXPECT_EQ(flow_shear_strain(Flow{SteadyShear{1e-4}}, 1000, 0.02), 1000 * 1e-4 * 0.02);
}

// Pure shear: Hencky strain rate t, Lx = exp(rate t), Ly = exp(-rate t) from the step count
// (area kept to round-off), no Lees-Edwards strain; sampled, not a shear of the box.
TEST(Flow, PureShearBoxAndStrain) {
  const Flow f = PureShear{3e-4};
  EXPECT_FALSE(flow_is_shear(f));
  EXPECT_TRUE(flow_samples(f));
  for (std::int64_t n : {0LL, 1LL, 5000LL, 123456LL}) {
    const double t = static_cast<double>(n) * 0.02;
    EXPECT_EQ(flow_strain(f, n, 0.02), static_cast<double>(n) * 3e-4 * 0.02);
    EXPECT_EQ(flow_shear_strain(f, n, 0.02), 0.0);
    const BoxScale s = flow_box_scale(f, n, 0.02);
    EXPECT_NEAR(s.x, std::exp(3e-4 * t), 1e-15 * s.x);
    EXPECT_NEAR(s.y, std::exp(-3e-4 * t), 1e-15);
    EXPECT_NEAR(s.x * s.y, 1.0, 4e-16);
    EXPECT_EQ(flow_rate(f, n, 0.02), 3e-4);
  }
  EXPECT_EQ(flow_rate_scale(f), 3e-4);
}
