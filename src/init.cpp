#include "shearjam/init.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <fmt/format.h>
#include <numbers>
#include <vector>

#include "shearjam/geometry.hpp"
#include "shearjam/random.hpp"
#include "shearjam/reorder.hpp"
#include "shearjam/trig.hpp"

namespace shearjam {

void place_random(Particles& p, const Box& box, std::uint64_t seed, double min_gap,
                  std::int64_t max_tries) {
  Rng rng(seed);
  const std::size_t n = p.size();
  if (!box.is_square()) throw std::invalid_argument("place_random: the box must be square");
  const double L = box.Lx;
  double amax = 0.0;
  for (double a : p.a) amax = std::max(amax, a);
  // Spines can only intersect when their centres are closer than a_i + a_j <= 2 amax, so a grid
  // of cells at least that wide needs only the 3x3 neighbourhood. Cells are taken in sheared
  // coordinates (x - gamma y, y), where the Lees-Edwards images form a plain square lattice;
  // a distance D there spans at most D sqrt(1 + gamma^2) in the first coordinate.
  double rmax = 0.0;
  for (double r : p.R) rmax = std::max(rmax, r);
  const double reach = (2.0 * amax + 2.0 * min_gap * rmax) * std::sqrt(1.0 + box.gamma * box.gamma);
  // At most ~2N cells: tiny spines (alpha -> 0) must not ask for a huge grid.
  const int ncap = std::max(3, static_cast<int>(std::sqrt(2.0 * static_cast<double>(n))));
  const bool any_check = amax > 0.0 || min_gap > 0.0;
  const int nc = any_check ? std::clamp(static_cast<int>(std::floor(L / reach)), 1, ncap) : 1;
  const bool grid = nc >= 3;
  std::vector<std::vector<std::int32_t>> cells(grid ? static_cast<std::size_t>(nc * nc) : 1);
  auto cell_of = [&](double x, double y) {
    double sx = x - box.gamma * y;
    sx -= std::floor(sx / L) * L;
    const int cx = std::min(static_cast<int>(sx / L * nc), nc - 1);
    const int cy = std::min(static_cast<int>(y / L * nc), nc - 1);
    return std::pair{cx, cy};
  };
  auto intersects = [&](std::size_t i, std::size_t j) {
    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
    box.minimum_image(dx, dy);
    const double pair_reach = p.a[i] + p.a[j] + min_gap * (p.R[i] + p.R[j]);
    if (dx * dx + dy * dy >= pair_reach * pair_reach) return false;
    Vec2 ui, uj;
    sin_cos(p.theta[i], ui.y, ui.x);
    sin_cos(p.theta[j], uj.y, uj.x);
    const SpineGeometry g = spine_distance({dx, dy}, ui, p.a[i], uj, p.a[j]);
    const double gap = min_gap * (p.R[i] + p.R[j]);
    return g.crossed || g.r2 < gap * gap;
  };
  for (std::size_t i = 0; i < n; ++i) {
    bool placed = false;
    for (std::int64_t tries = 0; tries < max_tries && !placed; ++tries) {
      p.x[i] = rng.uniform() * L;
      p.y[i] = rng.uniform() * L;
      p.theta[i] = (rng.uniform() - 0.5) * std::numbers::pi;
      if (!any_check) { // disks without clearance: point spines never intersect
        placed = true;
        break;
      }
      bool ok = true;
      if (grid) {
        const auto [cx, cy] = cell_of(p.x[i], p.y[i]);
        for (int oy = -1; oy <= 1 && ok; ++oy)
          for (int ox = -1; ox <= 1 && ok; ++ox) {
            const auto& c = cells[static_cast<std::size_t>(((cy + oy + nc) % nc) * nc +
                                                           (cx + ox + nc) % nc)];
            for (std::int32_t j : c)
              if (intersects(i, static_cast<std::size_t>(j))) {
                ok = false;
                break;
              }
          }
      } else {
        for (std::size_t j = 0; j < i && ok; ++j) ok = !intersects(i, j);
      }
      placed = ok;
    }
    if (!placed)
      throw PlacementError(fmt::format(
          "random placement failed: particle {} of {} still intersects another spine after {} "
          "tries; system.phi is too high for a random start at this alpha",
          i + 1, n, max_tries));
    if (grid) {
      const auto [cx, cy] = cell_of(p.x[i], p.y[i]);
      cells[static_cast<std::size_t>(cy * nc + cx)].push_back(static_cast<std::int32_t>(i));
    }
  }
}

void order_by_rows(Particles& p, double row_height) {
  // one tile holding each whole species: the rows order (reorder.cpp)
  order_by_blocks(p, row_height, std::max<std::size_t>(1, p.size()));
}

} // namespace shearjam
