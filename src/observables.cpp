#include "shearjam/observables.hpp"

#include <cmath>
#include <numbers>

#include "shearjam/drag.hpp"
#include "shearjam/drag_general.hpp"
#include "shearjam/trig.hpp"

namespace shearjam {

void measure(const Particles& p, const Box& box, const ForceTotals& tot, const double* omega,
             const VelocityGradient& G, double rate_scale, double strain, Sample& out) {
  const std::size_t n = p.size();
  const double inv_area = 1.0 / box.area();
  // Simple shear through Eq. 22 as written (the bits of every steady run), others through the
  // general moment (drag_general.hpp; the same numbers for simple shear up to round-off).
  const bool simple = G.xx == 0.0 && G.yx == 0.0 && G.yy == 0.0;
  out.strain = strain;
  for (int k = 0; k < 4; ++k) out.p_el[k] = tot.virial[k] * inv_area;
  double sdis[4] = {0, 0, 0, 0}, c2 = 0.0, s2 = 0.0, wsum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double m[4];
    if (simple)
      drag_moment(omega[i], p.theta[i], G.xy, p.area[i], p.I[i], p.dI[i], m);
    else
      drag_moment(G, omega[i], p.theta[i], p.area[i], p.I[i], p.dI[i], m);
    for (int k = 0; k < 4; ++k) sdis[k] += m[k];
    double s2i, c2i;
    sin_cos(2.0 * p.theta[i], s2i, c2i);
    c2 += c2i;
    s2 += s2i;
    wsum += omega[i];
  }
  for (int k = 0; k < 4; ++k) out.p_dis[k] = -sdis[k] * inv_area;
  const double inv_n = 1.0 / static_cast<double>(n);
  out.energy = tot.energy * inv_n;
  const auto tt = static_cast<double>(tot.by_type[0]), ts = static_cast<double>(tot.by_type[1]),
             ss = static_cast<double>(tot.by_type[2]);
  // Each contact belongs to two particles; side-side counts as two constraints (paper III B 1).
  out.Z = 2.0 * (tt + ts + 2.0 * ss) * inv_n;
  out.contacts[0] = 2.0 * tt * inv_n;
  out.contacts[1] = 2.0 * ts * inv_n;
  out.contacts[2] = 2.0 * ss * inv_n;
  out.nematic_c = c2 * inv_n;
  out.nematic_s = s2 * inv_n;
  out.rotation_rate = -wsum * inv_n / rate_scale;
}

double contact_direction_deg(double c, double s, int m) {
  const double period = 360.0 / m;
  double t = std::atan2(s, c) * 180.0 / std::numbers::pi / m; // (-180/m, 180/m]
  const double lo = 90.0 - 0.25 * period;
  while (t <= lo) t += period;
  while (t > lo + period) t -= period;
  return t;
}

StressDerived derive_stress(const double pt[4], double rate) {
  StressDerived d{};
  const double pxx = pt[0], pyy = pt[3], pxy = 0.5 * (pt[1] + pt[2]);
  d.p = 0.5 * (pxx + pyy);
  d.sigma = std::sqrt(0.25 * (pxx - pyy) * (pxx - pyy) + pxy * pxy);
  d.sigma_xy = -pxy;
  d.N1 = pyy - pxx;
  // Eq. 27; atan keeps theta_- in (-90, 90) degrees. With pxy = 0 exactly (pure shear of a
  // symmetric configuration) the quotient is 0/0 or +-inf: the eigenvector is then an axis.
  d.theta_minus_deg = pxy == 0.0 ? (pyy >= pxx ? 0.0 : 90.0)
                                 : std::atan((0.5 * (pyy - pxx) - d.sigma) / pxy) * 180.0 /
                                       std::numbers::pi;
  d.eta = d.sigma / rate;
  d.eta_p = d.p / rate;
  d.mu = d.sigma / d.p;
  d.J = rate / d.p;
  return d;
}

double nematic_theta2_deg(double c, double s) {
  double t = 0.5 * std::atan2(s, c) * 180.0 / std::numbers::pi;
  if (t <= -90.0) t += 180.0;
  return t;
}

} // namespace shearjam
