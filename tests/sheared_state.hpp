#pragma once
// Dense sheared configurations for tests: a System advanced from its random start.
#include "shearjam/init.hpp"
#include "shearjam/simulation.hpp"

#include <vector>

namespace testing_support {

// N particles at (alpha, phi) sheared at `rate` for `steps` Heun steps from the random start.
// Starting the step counter at start_strain / (rate dt) puts the Lees-Edwards offset anywhere.
inline shearjam::System sheared(long N, double alpha, double phi, double rate, long steps,
                                double start_strain = 0.0, long seed = 1) {
  shearjam::Config c;
  c.system.N = N;
  c.system.alpha = alpha;
  c.system.phi = phi;
  c.system.seed = seed;
  c.shear.rate = rate;
  shearjam::System s(c);
  s.step = std::llround(start_strain / (rate * c.integrator.dt));
  // Re-place in the box at its starting offset, so no spines cross through the boundary.
  s.box.gamma = shearjam::lees_edwards_offset(s.strain());
  shearjam::place_random(s.particles, s.box, static_cast<std::uint64_t>(seed), shearjam::kPlacementGap);
  s.nlist.invalidate();
  for (long k = 0; k < steps; ++k) s.advance(nullptr);
  return s;
}

// N particles at (alpha, phi) under pure shear at 2e-3 from their random start (the box deforms
// at every step: the scaled predictor, corrector and list test), to strain 1.
inline shearjam::System pure_sheared(long N, double alpha, double phi) {
  shearjam::Config c;
  c.system.N = N;
  c.system.alpha = alpha;
  c.system.phi = phi;
  c.shear.protocol = "pure";
  c.shear.rate = 2e-3;
  c.shear.strain = 1.0;
  c.shear.discard = 0.0;
  return shearjam::System(c);
}

// The systems of the tests that compare two ways of stepping: 0 disks (phi 0.84), 1 rods
// alpha = 4 and 2 alpha = 0.01 (phi 0.90) at their random start sheared at `rate`, with the
// Lees-Edwards offset near 1/2 (particles cross the sheared boundary at once), and 3 alpha = 1
// under pure shear (the box deforming at every step). 9000 particles.
inline shearjam::System step_variant(int variant, double rate) {
  const double alpha[] = {0.0, 4.0, 0.01};
  if (variant < 3)
    return sheared(9000, alpha[variant], variant == 0 ? 0.84 : 0.90, rate, 0, 0.4995);
  return pure_sheared(9000, 1.0, 0.85);
}

// Advances s by `steps` Heun steps, sampling every `every`-th (the last of each stretch);
// returns the samples.
inline std::vector<shearjam::Sample> advance_sampled(shearjam::System& s, int steps, int every) {
  std::vector<shearjam::Sample> out;
  for (int k = 0; k < steps; ++k) {
    if (k % every == every - 1) {
      out.emplace_back();
      s.advance(&out.back());
    } else {
      s.advance(nullptr);
    }
  }
  return out;
}

} // namespace testing_support
