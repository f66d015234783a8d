#include "shearjam/analysis/render.hpp"

#include <algorithm>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "shearjam/atomic_file.hpp"

namespace shearjam {
namespace {

constexpr double kPi = std::numbers::pi;

struct Rgb {
  double r, g, b;
};

// Cyclic colour wheel for an angle t in [0, 1): hue around the HSV circle, moderate value.
Rgb cyclic(double t) {
  t -= std::floor(t);
  const double h = 6.0 * t, x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  Rgb c{0, 0, 0};
  switch (static_cast<int>(h) % 6) {
  case 0: c = {1, x, 0}; break;
  case 1: c = {x, 1, 0}; break;
  case 2: c = {0, 1, x}; break;
  case 3: c = {0, x, 1}; break;
  case 4: c = {x, 0, 1}; break;
  default: c = {1, 0, x}; break;
  }
  const double v = 0.85, s = 0.75; // soften the primaries
  return {v * (1 - s + s * c.r), v * (1 - s + s * c.g), v * (1 - s + s * c.b)};
}

// Sequential map for t in [0, 1]: pale yellow to dark purple (perceptually ordered).
Rgb sequential(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const Rgb lo{0.99, 0.91, 0.62}, mid{0.85, 0.29, 0.36}, hi{0.18, 0.05, 0.35};
  auto mix = [](Rgb a, Rgb b, double u) { return Rgb{a.r + u * (b.r - a.r), a.g + u * (b.g - a.g), a.b + u * (b.b - a.b)}; };
  return t < 0.5 ? mix(lo, mid, 2 * t) : mix(mid, hi, 2 * t - 2 * 0.5);
}

void spherocylinder_path(cairo_t* cr, double x, double y, double theta, double a, double R) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, theta);
  cairo_new_sub_path(cr);
  cairo_arc(cr, a, 0, R, -0.5 * kPi, 0.5 * kPi);
  cairo_arc(cr, -a, 0, R, 0.5 * kPi, 1.5 * kPi);
  cairo_close_path(cr);
  cairo_restore(cr);
}

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

} // namespace

RenderView render_view(const Box& box, int width_px) {
  // The cell spans x in [min(0, gamma Ly), Lx + max(0, gamma Ly)], y in [0, Ly].
  const double Lx = box.Lx, Ly = box.Ly, gL = box.gamma * box.Ly;
  const double xmin = std::min(0.0, gL), xmax = Lx + std::max(0.0, gL);
  const double margin = 0.03 * std::max(Lx, Ly);
  RenderView v;
  v.width = width_px;
  v.scale = width_px / (xmax - xmin + 2 * margin);
  v.height = static_cast<int>(std::ceil((Ly + 2 * margin) * v.scale));
  v.ox = (margin - xmin) * v.scale;
  v.oy = v.height - margin * v.scale;
  return v;
}

std::vector<double> particle_pressure(const Particles& p, const std::vector<ContactRecord>& c) {
  std::vector<double> s(p.size(), 0.0);
  for (const auto& r : c) {
    const double w = 0.5 * (r.dx * r.fx + r.dy * r.fy);
    s[r.i] += w;
    s[r.j] += w;
  }
  for (std::size_t i = 0; i < s.size(); ++i) s[i] /= 2.0 * p.area[i];
  return s;
}

void render_configuration(const Particles& p, const Box& box,
                          const std::vector<ContactRecord>& contacts, const RenderOptions& opt,
                          const std::string& path) {
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  if (ext != ".png" && ext != ".svg" && ext != ".pdf")
    throw std::runtime_error(fmt::format("render: -o {}: unknown format (allowed: .png, .svg, .pdf)", path));
  const RenderView v = render_view(box, opt.width_px);
  replace_file_atomic(path, [&](const std::string& tmp) {
    Surface surf(ext == ".png"   ? cairo_image_surface_create(CAIRO_FORMAT_RGB24, v.width, v.height)
                 : ext == ".svg" ? cairo_svg_surface_create(tmp.c_str(), v.width, v.height)
                                 : cairo_pdf_surface_create(tmp.c_str(), v.width, v.height),
                 cairo_surface_destroy);
    Context ctx(cairo_create(surf.get()), cairo_destroy);
    cairo_t* cr = ctx.get();
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    // world coordinates from here on
    cairo_translate(cr, v.ox, v.oy);
    cairo_scale(cr, v.scale, -v.scale);
    const double Lx = box.Lx, Ly = box.Ly, g = box.gamma, gL = box.gamma * box.Ly;
    auto rhombus = [&] {
      cairo_move_to(cr, 0, 0);
      cairo_line_to(cr, Lx, 0);
      cairo_line_to(cr, Lx + gL, Ly);
      cairo_line_to(cr, gL, Ly);
      cairo_close_path(cr);
    };
    std::vector<double> pressure;
    double pmax = 0;
    if (opt.color == RenderOptions::Color::Stress) {
      pressure = particle_pressure(p, contacts);
      std::vector<double> sorted = pressure;
      std::sort(sorted.begin(), sorted.end());
      pmax = sorted.empty() ? 0 : sorted[static_cast<std::size_t>(0.99 * (sorted.size() - 1))];
    }
    // Each particle wrapped into the cell (sheared coordinate in [0, Lx)), drawn with its
    // images under the nine lattice shifts and clipped to the cell.
    std::vector<double> wx(p.size()), wy(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double y = p.y[i] - std::floor(p.y[i] / Ly) * Ly;
      double sx = p.x[i] - g * y;
      sx -= std::floor(sx / Lx) * Lx;
      wx[i] = sx + g * y;
      wy[i] = y;
    }
    rhombus();
    cairo_clip(cr);
    const double line = 0.04; // outline width (2R_s)
    {
      for (std::size_t i = 0; i < p.size(); ++i) {
        Rgb col{0.6, 0.6, 0.6};
        switch (opt.color) {
        case RenderOptions::Color::Orientation: col = cyclic(p.theta[i] / kPi); break;
        case RenderOptions::Color::Size: col = p.type[i] ? Rgb{0.27, 0.45, 0.77} : Rgb{0.93, 0.55, 0.23}; break;
        case RenderOptions::Color::Stress: col = sequential(pmax > 0 ? pressure[i] / pmax : 0); break;
        }
        for (int ny = -1; ny <= 1; ++ny)
          for (int nx = -1; nx <= 1; ++nx) {
            const double x = wx[i] + nx * Lx + ny * gL, y = wy[i] + ny * Ly;
            const double reach = p.a[i] + p.R[i];
            if (x + reach < std::min(0.0, gL) - reach || x - reach > Lx + std::max(0.0, gL) + reach ||
                y + reach < 0 || y - reach > Ly)
              continue;
            spherocylinder_path(cr, x, y, p.theta[i], p.a[i], p.R[i]);
            cairo_set_source_rgb(cr, col.r, col.g, col.b);
            cairo_fill_preserve(cr);
            cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
            cairo_set_line_width(cr, line);
            cairo_stroke(cr);
          }
      }
    }
    if (opt.forces && !contacts.empty()) {
      double fmax = 0;
      for (const auto& c : contacts) fmax = std::max(fmax, std::hypot(c.fx, c.fy));
      cairo_set_source_rgba(cr, 0.05, 0.05, 0.05, 0.85);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      for (const auto& c : contacts) {
        const double f = std::hypot(c.fx, c.fy);
        const double ux = std::cos(p.theta[c.i]), uy = std::sin(p.theta[c.i]);
        const double vx = std::cos(p.theta[c.j]), vy = std::sin(p.theta[c.j]);
        // contact point at (R_i / d_ij) r_ij from spine i (paper Eq. 5-7), in i's image frame
        const double nx = -c.dx + c.t * vx - c.s * ux, ny = -c.dy + c.t * vy - c.s * uy;
        const double w = p.R[c.i] / (p.R[c.i] + p.R[c.j]);
        for (int ny_ = -1; ny_ <= 1; ++ny_)
          for (int nx_ = -1; nx_ <= 1; ++nx_) {
            const double xi = wx[c.i] + nx_ * Lx + ny_ * gL, yi = wy[c.i] + ny_ * Ly;
            const double px = xi + c.s * ux + w * nx, py = yi + c.s * uy + w * ny;
            cairo_set_line_width(cr, 0.35 * f / fmax);
            cairo_move_to(cr, xi, yi);
            cairo_line_to(cr, px, py);
            cairo_line_to(cr, xi - c.dx, yi - c.dy);
            cairo_stroke(cr);
          }
      }
    }
    cairo_reset_clip(cr);
    rhombus();
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 2.0 / v.scale);
    cairo_stroke(cr);
    cairo_surface_flush(surf.get());
    if (ext == ".png" && cairo_surface_write_to_png(surf.get(), tmp.c_str()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(fmt::format("render: cannot write {}", path));
    ctx.reset();
    cairo_surface_finish(surf.get());
    if (cairo_surface_status(surf.get()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(fmt::format("render: Cairo failed writing {}", path));
  });
}

} // namespace shearjam
