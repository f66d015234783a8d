#pragma once
// Periodic box Lx x Ly with Lees-Edwards boundaries (paper Sec. II A, Fig. 2). The image of a
// point at y + Ly is shifted in x by gamma * Ly, where gamma is the Lees-Edwards offset strain,
// kept in (-1/2, 1/2]; the total strain is tracked by the caller. Simple shear and compression
// keep the box square (Lx = Ly); pure shear stretches it along x and shrinks it along y
// (flow.hpp), with gamma = 0.
#include <cmath>

namespace shearjam {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

// The box constants of the pair loops, precomputed once per evaluation: passed by value so that
// every kernel holds them in registers.
struct ImageBox {
  double Lx, inv_Lx, Ly, inv_Ly, gL; // gL = gamma Ly, the Lees-Edwards offset (2R_s)
};

struct Box {
  double Lx = 1.0;    // side along x, units of 2R_s; > 0
  double Ly = 1.0;    // side along y; > 0
  double gamma = 0.0; // Lees-Edwards offset strain, in (-1/2, 1/2]

  Box() = default;
  // All three explicitly (no two-argument form that could silently read gamma as Ly).
  Box(double lx, double ly, double g) : Lx(lx), Ly(ly), gamma(g) {}
  static Box square(double L, double g = 0.0) { return Box(L, L, g); }
  void set_square(double L) { Lx = Ly = L; }
  bool is_square() const { return Lx == Ly; }
  double area() const { return Lx * Ly; }
  double min_side() const { return Lx < Ly ? Lx : Ly; }

  ImageBox image() const { return {Lx, 1.0 / Lx, Ly, 1.0 / Ly, gamma * Ly}; }

  // Minimum-image separation of (dx, dy), in place. Exact whenever the true minimum image is
  // shorter than min(Lx, Ly)/2 (for a square box the image lattice has shortest vector L), for
  // any |gamma| <= 1/2 + eps.
  void minimum_image(double& dx, double& dy) const { minimum_image(dx, dy, image()); }

  // The same with the constants precomputed, for the pair loops (with Lx = Ly: the operations,
  // and so the bits, of the square box's original code).
  static void minimum_image(double& dx, double& dy, ImageBox b) {
    const double ny = round_nearest(dy * b.inv_Ly);
    dy -= ny * b.Ly;
    dx -= ny * b.gL;
    dx -= round_nearest(dx * b.inv_Lx) * b.Lx;
  }

  // Round to nearest, ties to even, exactly like nearbyint for |x| < 2^51, in two additions:
  // baseline x86-64 has no rounding instruction, and libm's nearbyint is a function call.
  // (Not folded by the compiler: that would need -ffast-math's reassociation.)
  static double round_nearest(double x) {
    constexpr double kMagic = 0x1.8p52;
    return (x + kMagic) - kMagic;
  }

  // Lattice periods removed by wrap(): the point moved by (-ny gamma Ly - nx Lx, -ny Ly).
  struct Shift {
    double ny = 0.0, nx = 0.0;
  };

  // Wraps a position into the primary cell 0 <= y < Ly, 0 <= x < Lx (in place). Crossing the
  // top or bottom edge shifts x by the Lees-Edwards offset. Round-off that would leave y == Ly
  // is absorbed so that the half-open interval always holds.
  Shift wrap(double& x, double& y) const {
    Shift s;
    s.ny = std::floor(y / Ly);
    y -= s.ny * Ly;
    if (y >= Ly) {
      y -= Ly;
      s.ny += 1.0;
    }
    x -= s.ny * gamma * Ly;
    s.nx = std::floor(x / Lx);
    x -= s.nx * Lx;
    if (x >= Lx) {
      x -= Lx;
      s.nx += 1.0;
    }
    return s;
  }
};

// Lees-Edwards offset strain for a total strain: gamma_total reduced into (-1/2, 1/2]
// (paper: gamma -> gamma - Lx/Ly whenever it exceeds Lx/2Ly; here Lx = Ly).
double lees_edwards_offset(double total_strain);

} // namespace shearjam
