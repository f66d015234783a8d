#include "shearjam/reorder.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "shearjam/block_split.hpp"
#include "shearjam/init.hpp"

namespace shearjam {

std::size_t block_columns(std::size_t tiles) {
  std::size_t c = 1;
  for (std::size_t d = 2; 2 * d <= tiles; ++d)
    if (tiles % d == 0) c = d;
  return c;
}

namespace {

// The order of one species' particles idx (indices into p), tiles of `tile` particles.
void species_order(const Particles& p, std::vector<std::size_t>& idx, double h, std::size_t tile) {
  const std::size_t n = idx.size(), c = block_columns((n + tile - 1) / tile);
  auto row = [&](std::size_t i) { return std::floor(p.y[i] / h); };
  auto rows = [&](std::size_t i, std::size_t j) {
    const double ri = row(i), rj = row(j);
    return ri < rj || (ri == rj && p.x[i] < p.x[j]);
  };
  if (c == 1) { // one column: the rows order itself
    std::stable_sort(idx.begin(), idx.end(), rows);
    return;
  }
  const auto at = [&](std::size_t k) { return idx.begin() + static_cast<std::ptrdiff_t>(k); };
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) {
    return p.y[i] < p.y[j] || (p.y[i] == p.y[j] && p.x[i] < p.x[j]);
  });
  for (std::size_t b = 0; b < n; b += c * tile) { // bands of c tiles, by y
    const std::size_t b1 = std::min(n, b + c * tile);
    std::stable_sort(at(b), at(b1), [&](std::size_t i, std::size_t j) {
      return p.x[i] < p.x[j] || (p.x[i] == p.x[j] && p.y[i] < p.y[j]);
    });
    for (std::size_t t = b; t < b1; t += tile) // tiles, by x; rows within each
      std::stable_sort(at(t), at(std::min(b1, t + tile)), rows);
  }
}

} // namespace

void order_by_blocks(Particles& p, double row_height, std::size_t tile) {
  const std::size_t n = p.size();
  const bool tags = !p.tag.empty();
  std::vector<std::size_t> idx;
  Doubles x(n), y(n), th(n);
  std::vector<std::int32_t> tag(tags ? n : 0);
  for (std::size_t b = 0; b < n;) {
    std::size_t e = b + 1;
    while (e < n && p.R[e] == p.R[b] && p.a[e] == p.a[b]) ++e;
    idx.resize(e - b);
    std::iota(idx.begin(), idx.end(), b);
    species_order(p, idx, row_height, tile);
    for (std::size_t k = 0; k < idx.size(); ++k) {
      x[b + k] = p.x[idx[k]];
      y[b + k] = p.y[idx[k]];
      th[b + k] = p.theta[idx[k]];
      if (tags) tag[b + k] = p.tag[idx[k]];
    }
    b = e;
  }
  p.x = std::move(x);
  p.y = std::move(y);
  p.theta = std::move(th);
  if (tags) p.tag = std::move(tag);
}

void renumber(Particles& p, double row_height) {
  if (p.tag.size() != p.size()) {
    p.tag.resize(p.size());
    std::iota(p.tag.begin(), p.tag.end(), 0);
  }
  order_by_blocks(p, row_height, kBlockParticles / 2);
}

} // namespace shearjam
