#pragma once
// Pictures of a configuration with Cairo: each particle as a true spherocylinder, coloured by
// orientation (cyclic over [0, 180) degrees), size or per-particle pressure; optionally the
// contact network (lines from the centres to the contact points, width proportional to |F|);
// the sheared unit cell drawn as its rhombus (paper Fig. 2) with particles wrapped into it.
#include <string>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

struct RenderOptions {
  enum class Color { Orientation, Size, Stress };
  Color color = Color::Orientation;
  bool forces = false;
  int width_px = 1400; // width of a PNG (vector formats use the same size in points)
};

// World (units of 2R_s) to picture coordinates: px = ox + scale x, py = oy - scale y.
struct RenderView {
  double scale = 1, ox = 0, oy = 0;
  int width = 0, height = 0;
};
RenderView render_view(const Box& box, int width_px);

// Per-particle pressure p_i = (1 / (2 A_i)) * (1/2) sum over its contacts of d_ij . F_ij
// (half of each contact's virial to each particle; k_e / (2R_s)^2).
std::vector<double> particle_pressure(const Particles& p, const std::vector<ContactRecord>& c);

// Writes the picture to path; the format follows the extension (.png, .svg, .pdf). Throws
// std::runtime_error for another extension or a Cairo failure.
void render_configuration(const Particles& p, const Box& box,
                          const std::vector<ContactRecord>& contacts, const RenderOptions& opt,
                          const std::string& path);

} // namespace shearjam
