#pragma once
// Particle state as structure-of-arrays. Positions in units of 2R_s, angles in radians.
// theta is kept continuous (never wrapped), so its change over a run counts rotations.
#include <cstdint>
#include <vector>

#include "shearjam/aligned.hpp"

namespace shearjam {

struct Particles {
  // dynamical state (arrays of 64-byte aligned doubles: aligned.hpp)
  Doubles x, y, theta;
  // per-particle constants
  Doubles R;                    // end-cap radius
  Doubles a;                    // spine half-length A = alpha R
  Doubles area;                 // A_i (Eq. 3)
  Doubles I;                    // inertia sum per unit area (Eq. 72)
  Doubles dI;                   // inertia difference per unit area (Eq. 73)
  std::vector<std::uint8_t> type; // 0 = small, 1 = big
  // Output index of each particle when large systems are renumbered in memory (reorder.hpp):
  // particle k is particle tag[k] of every file written. Empty: the identity.
  std::vector<std::int32_t> tag;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
};

// Builds N particles, the first N/2 small (R = 1/2) and the rest big (R = ratio/2); with
// ratio == 1 all are "small" and any N >= 1 is allowed. Positions are left at zero.
Particles make_bidisperse(std::size_t N, double alpha, double radius_ratio);

// Box side L from the packing fraction: L^2 = sum A_i / phi (Eq. 2, with Lx = Ly).
double box_length_for(const Particles& p, double phi);

} // namespace shearjam
