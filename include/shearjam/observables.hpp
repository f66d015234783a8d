#pragma once
// Instantaneous observables of one configuration (paper Sec. II B): sampled every
// sample_every strain, averaged in statistics/summary code.
#include <cstdint>

#include "shearjam/box.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

struct Sample {
  double strain = 0.0;     // total strain of the configuration
  double p_el[4] = {};     // elastic stress tensor, Eq. 20, row-major xx,xy,yx,yy (k_e/(2R_s)^2)
  double p_dis[4] = {};    // dissipative stress tensor, Eq. 21-22
  double energy = 0.0;     // elastic energy per particle (k_e)
  double Z = 0.0;          // contacts per particle, side-side counted twice, rattlers included
  double contacts[3] = {}; // contacts per particle by type: tip-tip, tip-side, side-side
  double nematic_c = 0.0;  // <cos 2 theta> over particles
  double nematic_s = 0.0;  // <sin 2 theta> over particles
  double rotation_rate = 0.0; // -<d theta/dt> / rate over particles
};

// Fills a Sample from the first Heun stage: the elastic pair loop totals, and the angular
// velocities omega (Eq. 19) evaluated at the same configuration, so that the total stress is
// symmetric to round-off.
void measure(const Particles& p, const Box& box, const ForceTotals& tot, const double* omega,
             double rate, double strain, Sample& out);

// Quantities derived from a stress tensor (paper Eq. 24-30); the tensor is symmetrised first.
struct StressDerived {
  double p, sigma, sigma_xy, N1, theta_minus_deg, eta, eta_p, mu, J;
};
StressDerived derive_stress(const double ptot[4], double rate);

// S2 = |<e^{2 i theta}>| and director angle theta2 in degrees, (-90, 90].
inline double nematic_S2(double c, double s) { return std::hypot(c, s); }
double nematic_theta2_deg(double c, double s);

} // namespace shearjam
