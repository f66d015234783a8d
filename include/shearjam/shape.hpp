#pragma once
// Single-particle shape properties of a 2D spherocylinder of end-cap radius R and spine
// half-length A = alpha R (paper Eq. 1, 3, 72, 73). Lengths in units of 2R_s.
#include <cmath>
#include <numbers>

namespace shearjam {

// Area R^2 (pi + 4 alpha) (Eq. 3). R > 0, alpha >= 0.
inline double sc_area(double R, double alpha) { return R * R * (std::numbers::pi + 4.0 * alpha); }

// Perimeter 2 pi R + 4 A.
inline double sc_perimeter(double R, double alpha) {
  return 2.0 * std::numbers::pi * R + 4.0 * alpha * R;
}

// Sum of the two eigenvalues of the moment-of-inertia tensor per unit area, I (Eq. 72),
// units of length^2.
inline double sc_inertia_sum(double R, double alpha) {
  const double pi = std::numbers::pi;
  const double a = alpha;
  return (3.0 * pi + 24.0 * a + 6.0 * pi * a * a + 8.0 * a * a * a) / (6.0 * (pi + 4.0 * a)) * R *
         R;
}

// Difference of the eigenvalues, Delta I (Eq. 73), units of length^2; zero for a disk.
inline double sc_inertia_diff(double R, double alpha) {
  const double pi = std::numbers::pi;
  const double a = alpha;
  return (4.0 + 3.0 * pi * a + 4.0 * a * a) / (3.0 * (pi + 4.0 * a)) * a * R * R;
}

} // namespace shearjam
