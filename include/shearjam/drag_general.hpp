#pragma once
// Drag against a host fluid with a general, uniform velocity gradient G: u_host(r) = G r,
// i.e. u_a = G_ab r_b (units 1/t0). Derived from the area integral of the local drag, Eq. 8,
// f(dr) = -k_d [v + omega z x dr - G (r_c + dr)] (k_d = 1), with the second moments of the
// particle about its centre M = A [I/2 1 + dI/2 (cos 2theta, sin 2theta; sin 2theta,
// -cos 2theta)] (I, dI per unit area, Eq. 72-73):
//   force  F = -A (v - G r_c);
//   torque tau = -A I [omega - w(G) - (e/2) ((G_yx + G_xy) cos 2theta + (G_yy - G_xx) sin 2theta)],
//          w(G) = (G_yx - G_xy)/2 the host's angular velocity, e = dI/I: the vorticity turns the
//          particle, the strain rate aligns it with its extension axis;
//   moment Sigma_ab = int dr_a f_b (Eq. 22 generalised).
// Simple shear (G_xy = rate, others 0) gives exactly Eq. 13-15 and 22 (drag.hpp); pure shear
// G = diag(rate, -rate) turns an isolated rod as tan theta(t) = tan theta_0 exp(-2 e rate t),
// onto the extension axis; isotropic compression G = -rate 1 exerts no torque at all.
#include "shearjam/trig.hpp"

namespace shearjam {

struct VelocityGradient {
  double xx = 0.0, xy = 0.0, yx = 0.0, yy = 0.0; // u_x = xx x + xy y, u_y = yx x + yy y
  static VelocityGradient simple_shear(double rate) { return {0.0, rate, 0.0, 0.0}; }
  static VelocityGradient pure_shear(double rate) { return {rate, 0.0, 0.0, -rate}; }
  static VelocityGradient compression(double rate) { return {-rate, 0.0, 0.0, -rate}; }
};

// Dissipative force on a particle of area A at centre (x, y) moving with velocity (vx, vy).
inline void drag_force(const VelocityGradient& G, double vx, double vy, double x, double y,
                       double area, double& fx, double& fy) {
  fx = -area * (vx - (G.xx * x + G.xy * y));
  fy = -area * (vy - (G.yx * x + G.yy * y));
}

// Angular velocity of an isolated particle (zero torque) at orientation theta, e = dI/I.
inline double host_rotation(const VelocityGradient& G, double theta, double e) {
  double s2, c2;
  sin_cos(2.0 * theta, s2, c2);
  return 0.5 * (G.yx - G.xy) + 0.5 * e * ((G.yx + G.xy) * c2 + (G.yy - G.xx) * s2);
}

// Dissipative torque for angular velocity omega.
inline double drag_torque(const VelocityGradient& G, double omega, double theta, double area,
                          double I, double dI) {
  return -area * I * (omega - host_rotation(G, theta, dI / I));
}

// Dissipative force-moment tensor, row-major {xx, xy, yx, yy}: Sigma_ab = int dr_a f_b.
inline void drag_moment(const VelocityGradient& G, double omega, double theta, double area,
                        double I, double dI, double out[4]) {
  double s2, c2;
  sin_cos(2.0 * theta, s2, c2);
  const double k = 0.5 * area * I, e = dI / I;
  const double Mxx = k * (1.0 + e * c2), Myy = k * (1.0 - e * c2), Mxy = k * e * s2;
  out[0] = omega * Mxy + G.xx * Mxx + G.xy * Mxy;
  out[1] = -omega * Mxx + G.yx * Mxx + G.yy * Mxy;
  out[2] = omega * Myy + G.xx * Mxy + G.xy * Myy;
  out[3] = -omega * Mxy + G.yx * Mxy + G.yy * Myy;
}

} // namespace shearjam
