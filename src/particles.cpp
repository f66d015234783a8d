#include "shearjam/particles.hpp"

#include <numeric>

#include "shearjam/shape.hpp"

namespace shearjam {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &theta, &R, &a, &area, &I, &dI}) v->assign(n, 0.0);
  type.assign(n, 0);
}

Particles make_bidisperse(std::size_t N, double alpha, double radius_ratio) {
  Particles p;
  p.resize(N);
  const bool bidisperse = radius_ratio != 1.0;
  for (std::size_t i = 0; i < N; ++i) {
    const bool big = bidisperse && i >= N / 2;
    const double R = big ? 0.5 * radius_ratio : 0.5; // 2 R_s = 1
    p.type[i] = big ? 1 : 0;
    p.R[i] = R;
    p.a[i] = alpha * R;
    p.area[i] = sc_area(R, alpha);
    p.I[i] = sc_inertia_sum(R, alpha);
    p.dI[i] = sc_inertia_diff(R, alpha);
  }
  return p;
}

double box_length_for(const Particles& p, double phi) {
  const double total = std::accumulate(p.area.begin(), p.area.end(), 0.0);
  return std::sqrt(total / phi);
}

} // namespace shearjam
