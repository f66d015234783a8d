#pragma once
// Square periodic box of side L with Lees-Edwards boundaries (paper Sec. II A, Fig. 2).
// The image of a point at y + L is shifted in x by gamma * L, where gamma is the Lees-Edwards
// offset strain, kept in (-1/2, 1/2]; the total strain is tracked by the caller.
#include <cmath>

namespace shearjam {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

struct Box {
  double L = 1.0;     // side length, units of 2R_s; L > 0
  double gamma = 0.0; // Lees-Edwards offset strain, in (-1/2, 1/2]

  // Minimum-image separation of (dx, dy), in place. Exact whenever the true minimum image is
  // shorter than L/2 (the image lattice has shortest vector L), for any |gamma| <= 1/2 + eps.
  void minimum_image(double& dx, double& dy) const {
    const double ny = std::nearbyint(dy / L);
    dy -= ny * L;
    dx -= ny * gamma * L;
    dx -= std::nearbyint(dx / L) * L;
  }

  // Branch-free minimum image for the pair loop, valid when |dy| < 3L/2 and, after the
  // Lees-Edwards shift, |dx| < 3L/2: true for any two positions of wrapped particles moved by
  // less than L/4 since their last wrap (the Heun predictor moves them by far less).
  void minimum_image_near(double& dx, double& dy) const {
    const double h = 0.5 * L;
    const double ny = static_cast<double>(dy > h) - static_cast<double>(dy < -h);
    dy -= ny * L;
    dx -= ny * gamma * L;
    const double nx = static_cast<double>(dx > h) - static_cast<double>(dx < -h);
    dx -= nx * L;
  }

  // Lattice periods removed by wrap(): the point moved by (-ny gamma L - nx L, -ny L).
  struct Shift {
    double ny = 0.0, nx = 0.0;
  };

  // Wraps a position into the primary cell 0 <= y < L, 0 <= x < L (in place). Crossing the
  // top or bottom edge shifts x by the Lees-Edwards offset. Round-off that would leave y == L
  // is absorbed so that the half-open interval always holds.
  Shift wrap(double& x, double& y) const {
    Shift s;
    s.ny = std::floor(y / L);
    y -= s.ny * L;
    if (y >= L) {
      y -= L;
      s.ny += 1.0;
    }
    x -= s.ny * gamma * L;
    s.nx = std::floor(x / L);
    x -= s.nx * L;
    if (x >= L) {
      x -= L;
      s.nx += 1.0;
    }
    return s;
  }
};

// Lees-Edwards offset strain for a total strain: gamma_total reduced into (-1/2, 1/2]
// (paper: gamma -> gamma - Lx/Ly whenever it exceeds Lx/2Ly; here Lx = Ly).
double lees_edwards_offset(double total_strain);

} // namespace shearjam
