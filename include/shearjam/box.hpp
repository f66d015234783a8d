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
  void minimum_image(double& dx, double& dy) const { minimum_image(dx, dy, L, 1.0 / L, gamma * L); }

  // The same with 1/L and gamma L precomputed, for the pair loop.
  static void minimum_image(double& dx, double& dy, double L, double inv_L, double gamma_L) {
    const double ny = round_nearest(dy * inv_L);
    dy -= ny * L;
    dx -= ny * gamma_L;
    dx -= round_nearest(dx * inv_L) * L;
  }

  // Round to nearest, ties to even, exactly like nearbyint for |x| < 2^51, in two additions:
  // baseline x86-64 has no rounding instruction, and libm's nearbyint is a function call.
  // (Not folded by the compiler: that would need -ffast-math's reassociation.)
  static double round_nearest(double x) {
    constexpr double kMagic = 0x1.8p52;
    return (x + kMagic) - kMagic;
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
