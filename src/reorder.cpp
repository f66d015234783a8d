#include "shearjam/reorder.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

namespace shearjam {

std::uint64_t hilbert_index(unsigned bits, std::uint32_t cx, std::uint32_t cy) {
  // From the top level down: the quadrant (rx, ry) gives two bits of the index, and the
  // sub-square is reflected and transposed so that the curve inside it enters where the
  // previous quadrant's curve left.
  std::uint64_t d = 0;
  for (std::uint32_t s = bits == 0 ? 0u : 1u << (bits - 1); s > 0; s >>= 1) {
    const std::uint32_t rx = (cx & s) ? 1u : 0u, ry = (cy & s) ? 1u : 0u;
    d += static_cast<std::uint64_t>(s) * s * ((3u * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        cx = s - 1 - (cx & (s - 1));
        cy = s - 1 - (cy & (s - 1));
      }
      std::swap(cx, cy);
    }
    cx &= s - 1;
    cy &= s - 1;
  }
  return d;
}

void order_along_curve(Particles& p, double cell, double L) {
  const std::size_t n = p.size();
  if (p.tag.size() != n) {
    p.tag.resize(n);
    std::iota(p.tag.begin(), p.tag.end(), 0);
  }
  const auto ncell = static_cast<std::int64_t>(std::max(1.0, std::floor(L / cell)));
  unsigned bits = 0;
  while ((std::int64_t{1} << bits) < ncell) ++bits;
  const double inv = static_cast<double>(ncell) / L;
  auto cell_of = [&](double v) {
    const auto k = static_cast<std::int64_t>(std::floor(v * inv));
    return static_cast<std::uint32_t>(std::clamp<std::int64_t>(k, 0, ncell - 1));
  };
  std::vector<std::pair<std::uint64_t, std::size_t>> key;
  std::vector<double> x(n), y(n), th(n);
  std::vector<std::int32_t> tag(n);
  for (std::size_t b = 0; b < n;) {
    std::size_t e = b + 1;
    while (e < n && p.R[e] == p.R[b] && p.a[e] == p.a[b]) ++e;
    key.resize(e - b);
    for (std::size_t k = b; k < e; ++k)
      key[k - b] = {hilbert_index(bits, cell_of(p.x[k]), cell_of(p.y[k])), k};
    std::sort(key.begin(), key.end()); // pairs: ties in the current order
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t from = key[k - b].second;
      x[k] = p.x[from];
      y[k] = p.y[from];
      th[k] = p.theta[from];
      tag[k] = p.tag[from];
    }
    b = e;
  }
  p.x.swap(x);
  p.y.swap(y);
  p.theta.swap(th);
  p.tag.swap(tag);
}

} // namespace shearjam
