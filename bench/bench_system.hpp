#pragma once
// A sheared system brought past its initial transient, for benchmarks.
#include "shearjam/simulation.hpp"

namespace shearjam::bench {

// N particles at (alpha, phi), rate 1e-4, after `warm` Heun steps from the random start.
inline System warmed_system(long N, double alpha, double phi, long warm,
                            double skin = kAutoSkin) {
  Config c;
  c.system.N = N;
  c.system.alpha = alpha;
  c.system.phi = phi;
  c.shear.rate = 1e-4;
  System s(c, skin);
  for (long k = 0; k < warm; ++k) s.advance(nullptr);
  return s;
}

} // namespace shearjam::bench
