#pragma once
// Shared pieces of the benchmarks: a sheared system brought past its initial transient, the
// configuration of a run from a saved state, a median.
#include <algorithm>
#include <string>
#include <vector>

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

// N particles at (alpha, phi), rate 1e-4, starting from the GSD frame `from` (the rest the
// defaults of shearjam run).
inline Config config_from(const std::string& from, long N, double alpha, double phi) {
  Config c;
  c.init.from = from;
  c.system.N = N;
  c.system.alpha = alpha;
  c.system.phi = phi;
  c.shear.rate = 1e-4;
  return c;
}

// The upper median (the middle element for odd sizes).
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

} // namespace shearjam::bench
