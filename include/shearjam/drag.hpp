#pragma once
// Drag relative to the affinely sheared host fluid v_host = rate * y * x_hat (paper Eq. 12-15,
// 22). Units: k_d = 1, time in t0 = (2R_s)^2 k_d / k_e. "area" is the particle area A_i,
// "I" and "dI" the inertia sum and difference per unit area (Eq. 72-73, units length^2).
#include <cmath>

#include "shearjam/trig.hpp"

namespace shearjam {

// f of Eq. 15 from cos(2 theta) and e = dI/I (0 <= e < 1): 0.5 (1 - e cos 2theta).
inline double drag_f_e(double cos2theta, double e) {
  return 0.5 * (1.0 - e * cos2theta);
}

// f of Eq. 15 from cos(2 theta) (the pair loop has cos 2theta = ux^2 - uy^2 at hand).
inline double drag_f_cos2(double cos2theta, double I, double dI) {
  return drag_f_e(cos2theta, dI / I);
}

// f(theta) of Eq. 15: the isolated-particle angular velocity is -rate * f(theta).
inline double drag_f(double theta, double I, double dI) {
  double s2, c2;
  sin_cos(2.0 * theta, s2, c2);
  return drag_f_cos2(c2, I, dI);
}

// Dissipative force on a particle moving with centre velocity (vx, vy) at height y (Eq. 13).
inline void drag_force(double vx, double vy, double y, double rate, double area, double& fx,
                       double& fy) {
  fx = -area * (vx - rate * y);
  fy = -area * vy;
}

// Dissipative torque for angular velocity omega at orientation theta (Eq. 14).
inline double drag_torque(double omega, double theta, double rate, double area, double I,
                          double dI) {
  return -area * I * (omega + rate * drag_f(theta, I, dI));
}

// Dissipative force-moment tensor Sigma_dis (Eq. 22), row-major {xx, xy, yx, yy}.
inline void drag_moment(double omega, double theta, double rate, double area, double I, double dI,
                        double out[4]) {
  const double kappa = 0.5 * area * I;
  const double e = dI / I;
  double s2, c2;
  sin_cos(2.0 * theta, s2, c2);
  out[0] = kappa * (omega + rate) * e * s2;
  out[1] = -kappa * omega * (1.0 + e * c2);
  out[2] = kappa * (omega + rate) * (1.0 - e * c2);
  out[3] = -kappa * omega * e * s2;
}

} // namespace shearjam
