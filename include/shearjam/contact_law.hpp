#pragma once
// The contact law, written once (after HOOMD-blue's pair evaluators) and called by every kernel:
// the scalar pair_force (contact.hpp; sampled rods and the references' cross-check), the
// sampled disk loop (forces.cpp) and the blocked disk and rod kernels (pair_blocks.hpp, serial
// and threaded). One-sided harmonic repulsion on the spine-spine distance r (paper Eq. 4-5):
//   U = (k_e/2) (1 - r/d_ij)^2 for r < d_ij, d_ij = R_i + R_j,   F = -dU/dr = (k_e/d_ij)(1 - r/d_ij),
// acting along the separation vector of the closest spine points, so the force on i is
// c (P_i - P_j) with c = |F| / r. Units: k_e = 1, lengths 2R_s.
#include <algorithm>

namespace shearjam {

struct HarmonicContact {
  double overlap; // 1 - r/d_ij, clamped at 0 (a listed pair out of contact adds exact zeros)
  double c;       // |F| / r = overlap / (d_ij r)   (k_e / (2R_s)^2)
  double energy() const { return 0.5 * overlap * overlap; } // k_e, the pair counted once
};

// From the squared distance r2 and r = sqrt(r2) (the caller guards r > 0 as its kernel
// needs): one division, inv = 1/(d_ij r), overlap = 1 - r^2 inv. Branch-free, so the blocked
// kernels vectorise over pairs of which about half touch.
__attribute__((always_inline)) inline HarmonicContact harmonic_contact(double r2, double r,
                                                                       double dij) {
  const double inv = 1.0 / (dij * r);
  const double overlap = std::max(0.0, 1.0 - r2 * inv);
  return {overlap, overlap * inv};
}

} // namespace shearjam
