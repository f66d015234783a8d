#include "shearjam/trig.hpp"

#include <cmath>

#include "shearjam/multiversion.hpp"

namespace shearjam {

SHEARJAM_MULTIVERSION void sin_cos_array(const double* th_in, double* s_out, double* c_out,
                                         std::size_t n) {
  const double* __restrict th = th_in;
  double* __restrict s = s_out, * __restrict c = c_out;
  std::size_t outside = 0; // a count, not a branch, so the loop vectorises
  for (std::size_t i = 0; i < n; ++i) {
    sin_cos(th[i], s[i], c[i]);
    outside += !(std::abs(th[i]) <= kTrigReductionLimit);
  }
  if (outside == 0) [[likely]]
    return;
  for (std::size_t i = 0; i < n; ++i)
    if (!(std::abs(th[i]) <= kTrigReductionLimit)) ::sincos(th[i], &s[i], &c[i]);
}

} // namespace shearjam
