#pragma once
// Seeded, reproducible random numbers: std::mt19937_64 (fully specified by the standard) with
// our own mapping to [0, 1), so results do not depend on the standard library's distributions.
#include <cstdint>
#include <random>

namespace shearjam {

class Rng {
public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  // Uniform on [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }

private:
  std::mt19937_64 gen_;
};

} // namespace shearjam
