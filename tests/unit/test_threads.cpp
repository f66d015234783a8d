// Threads change no bit: whole Heun runs on 1, 2 and 3 threads end in identical states
// (positions, angles, list rebuilds) and identical samples. N = 5000 so that every threaded
// loop really splits (per-particle loops chunk at kParticleChunk = 4096 particles, the pair
// pass at 256 pairs, the gather at 256 particles), with list rebuilds, sampled steps, particles
// wrapping through the Lees-Edwards boundary and a reset of the offset during the run.
#include <gtest/gtest.h>

#include <cstring>

#include "shearjam/parallel.hpp"
#include "sheared_state.hpp"

using namespace shearjam;

namespace {

struct Outcome {
  std::vector<double> x, y, theta;
  std::uint64_t builds = 0;
  std::vector<Sample> samples;
};

Outcome run_on(int threads, double alpha, double phi) {
  // start at strain 0.4995 so that the offset resets within the run
  System s = testing_support::sheared(5000, alpha, phi, 1e-3, 0, 0.4995);
  s.set_threads(threads);
  Outcome o;
  for (int k = 0; k < 400; ++k) {
    if (k % 100 == 99) {
      o.samples.emplace_back();
      s.advance(&o.samples.back());
    } else {
      s.advance(nullptr);
    }
  }
  o.x = s.particles.x;
  o.y = s.particles.y;
  o.theta = s.particles.theta;
  o.builds = s.nlist.builds();
  return o;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

} // namespace

class ThreadsChangeNoBit : public ::testing::TestWithParam<double> {};

TEST_P(ThreadsChangeNoBit, WholeRun) {
  const double alpha = GetParam();
  const double phi = alpha == 0.0 ? 0.84 : 0.90;
  const Outcome one = run_on(1, alpha, phi);
  EXPECT_GT(one.builds, 2u); // rebuilds happened inside the run
  for (int threads : {2, 3}) {
    const Outcome t = run_on(threads, alpha, phi);
    EXPECT_TRUE(same_bits(t.x, one.x)) << threads << " threads";
    EXPECT_TRUE(same_bits(t.y, one.y)) << threads << " threads";
    EXPECT_TRUE(same_bits(t.theta, one.theta)) << threads << " threads";
    EXPECT_EQ(t.builds, one.builds);
    ASSERT_EQ(t.samples.size(), one.samples.size());
    for (std::size_t k = 0; k < one.samples.size(); ++k) {
      EXPECT_EQ(std::memcmp(t.samples[k].p_el, one.samples[k].p_el, sizeof one.samples[k].p_el), 0);
      EXPECT_EQ(t.samples[k].energy, one.samples[k].energy);
      EXPECT_EQ(t.samples[k].nematic_c, one.samples[k].nematic_c);
      EXPECT_EQ(t.samples[k].rotation_rate, one.samples[k].rotation_rate);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Alphas, ThreadsChangeNoBit, ::testing::Values(0.0, 0.01, 4.0));

TEST(Threads, ZeroMeansEveryCore) {
  EXPECT_GE(resolve_threads(0), 1);
  EXPECT_EQ(resolve_threads(3), 3);
}
