#include "shearjam/species.hpp"

#include <cstring>

namespace shearjam {
namespace {

// Bitwise equality: +0 and -0 differ, a NaN equals itself, so "the same bits" is literal.
bool same(double x, double y) {
  return std::memcmp(&x, &y, sizeof(double)) == 0;
}

} // namespace

Species species_of(const Particles& p) {
  Species s;
  if (p.type.size() != p.size()) return s; // no types to key the tables by
  bool seen[2] = {false, false};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const unsigned k = p.type[i];
    if (k > 1) return Species{};
    // the expressions of Mobility's constructor (integrator.cpp)
    const double R = p.R[i], a = p.a[i], ia = 1.0 / p.area[i], I = p.I[i], e = p.dI[i] / p.I[i];
    if (!seen[k]) {
      seen[k] = true;
      s.R[k] = R, s.a[k] = a, s.inv_area[k] = ia, s.I[k] = I, s.e[k] = e;
    } else if (!same(s.R[k], R) || !same(s.a[k], a) || !same(s.inv_area[k], ia) ||
               !same(s.I[k], I) || !same(s.e[k], e)) {
      return Species{};
    }
  }
  s.on = seen[0] || seen[1];
  return s;
}

} // namespace shearjam
