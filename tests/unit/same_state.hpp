#pragma once
// Bit-for-bit comparisons of two runs' states, for the tests of paths that promise the same bits
// (threads, one sweep, the predictor in the first pass).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/particles.hpp"

namespace testing_support {

template <class A, class B>
bool same_bits(const std::vector<double, A>& a, const std::vector<double, B>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Positions, angles and the box of two runs, bit for bit.
inline void expect_same_state(const shearjam::Particles& p1, const shearjam::Box& b1,
                              const shearjam::Particles& p2, const shearjam::Box& b2,
                              const std::string& what) {
  EXPECT_TRUE(same_bits(p1.x, p2.x)) << what;
  EXPECT_TRUE(same_bits(p1.y, p2.y)) << what;
  EXPECT_TRUE(same_bits(p1.theta, p2.theta)) << what;
  EXPECT_EQ(b1.Lx, b2.Lx) << what;
  EXPECT_EQ(b1.Ly, b2.Ly) << what;
  EXPECT_EQ(b1.gamma, b2.gamma) << what;
}

} // namespace testing_support
