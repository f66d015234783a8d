// Rendering: the picture file has the right format and size, and the pixel at each particle's
// centre has that particle's colour (size colouring: small orange, big blue).
#include <gtest/gtest.h>

#include <cairo.h>
#include <cmath>

#include "shearjam/analysis/render.hpp"
#include "tmp_dir.hpp"

using namespace shearjam;

TEST(Render, PngPixelsAtParticleCentres) {
  testing_support::TmpDir d;
  Particles p = make_bidisperse(4, 2.0, 1.4);
  const Box box = Box::square(12.0, 0.25);
  p.x = {3.0, 8.0, 3.5, 9.0};
  p.y = {3.0, 3.0, 8.5, 9.0};
  p.theta = {0.0, 1.0, 2.0, -0.5};
  RenderOptions opt;
  opt.color = RenderOptions::Color::Size;
  opt.width_px = 600;
  const std::string file = d.file("c.png");
  render_configuration(p, box, {}, opt, file);
  cairo_surface_t* s = cairo_image_surface_create_from_png(file.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  const RenderView v = render_view(box, opt.width_px);
  EXPECT_EQ(cairo_image_surface_get_width(s), v.width);
  EXPECT_EQ(cairo_image_surface_get_height(s), v.height);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  auto pixel = [&](double x, double y) {
    const int px = static_cast<int>(std::lround(v.ox + v.scale * x));
    const int py = static_cast<int>(std::lround(v.oy - v.scale * y));
    const auto* q = reinterpret_cast<const std::uint32_t*>(data + py * stride) + px;
    return std::array<int, 3>{static_cast<int>((*q >> 16) & 255), static_cast<int>((*q >> 8) & 255),
                              static_cast<int>(*q & 255)};
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = pixel(p.x[i], p.y[i]);
    if (p.type[i] == 0) { // small: orange (0.93, 0.55, 0.23)
      EXPECT_NEAR(c[0], 237, 2) << i;
      EXPECT_NEAR(c[2], 59, 2) << i;
    } else { // big: blue (0.27, 0.45, 0.77)
      EXPECT_NEAR(c[0], 69, 2) << i;
      EXPECT_NEAR(c[2], 196, 2) << i;
    }
  }
  // empty space inside the cell is white
  const auto w = pixel(6.0, 6.0);
  EXPECT_EQ(w[0], 255);
  EXPECT_EQ(w[1], 255);
  cairo_surface_destroy(s);
  // vector formats by extension; anything else is refused
  render_configuration(p, box, {}, opt, d.file("c.svg"));
  render_configuration(p, box, {}, opt, d.file("c.pdf"));
  EXPECT_EQ(testing_support::slurp(d.file("c.pdf")).substr(0, 5), "%PDF-");
  EXPECT_NE(testing_support::slurp(d.file("c.svg")).find("<svg"), std::string::npos);
  EXPECT_THROW(render_configuration(p, box, {}, opt, d.file("c.bmp")), std::runtime_error);
}
