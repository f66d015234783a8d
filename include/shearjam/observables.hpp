#pragma once
// Instantaneous observables of one configuration (paper Sec. II B): sampled every
// sample_every strain, averaged in statistics/summary code.
#include <cmath>
#include <cstdint>

#include "shearjam/box.hpp"
#include "shearjam/drag_general.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

struct Sample {
  double strain = 0.0;     // total strain of the configuration
  double p_el[4] = {};     // elastic stress tensor, Eq. 20, row-major xx,xy,yx,yy (k_e/(2R_s)^2)
  double p_dis[4] = {};    // dissipative stress tensor, Eq. 21-22
  double energy = 0.0;     // elastic energy per particle (k_e)
  double Z = 0.0;          // contacts per particle, side-side counted twice, rattlers included
  double contacts[3] = {}; // 2 x contacts / N by type (tip-tip, tip-side, side-side); sum Z
  double nematic_c = 0.0;  // <cos 2 theta> over particles
  double nematic_s = 0.0;  // <sin 2 theta> over particles
  double rotation_rate = 0.0; // -<d theta/dt> / rate over particles
  // Contact statistics (contacts.hpp), all per particle (divided by N):
  double nonrattlers = 0.0; // fraction of particles that are not rattlers
  double z_nr = 0.0;        // contact ends among non-rattlers, side-side twice
  double z_nr_once = 0.0;   // the same, side-side once
  double ends = 0.0;        // contact ends (2 per contact, rattlers included)
  double ends_flat = 0.0;   // of which located on flat sides
  double force_ends = 0.0;  // sum of |F| over contact ends (Eq. 44: F_total)
  double cos_m[3] = {};     // sum over ends of cos(m theta), m = 2, 4, 6 (Eq. 40)
  double sin_m[3] = {};
};

// Fills a Sample from the first Heun stage: the elastic pair loop totals, and the angular
// velocities omega (Eq. 19) evaluated at the same configuration, so that the total stress is
// symmetric to round-off. G is the host's velocity gradient now (simple shear: G.xy = the
// shear rate); rate_scale the rate that normalises rotation_rate (the rate itself in steady
// shear, amplitude omega in oscillatory, eps_dot in pure shear).
void measure(const Particles& p, const Box& box, const ForceTotals& tot, const double* omega,
             const VelocityGradient& G, double rate_scale, double strain, Sample& out);

// Quantities derived from a stress tensor (paper Eq. 24-30); the tensor is symmetrised first.
struct StressDerived {
  double p, sigma, sigma_xy, N1, theta_minus_deg, eta, eta_p, mu, J;
};
StressDerived derive_stress(const double ptot[4], double rate);

// Contact order parameter C_m = |<e^{i m theta}>| (Eq. 40) from sums over contact ends, and
// its direction theta_m in degrees (Eq. 41), meaningful modulo P = 360/m: reported in
// (90 - P/4, 90 + 3P/4], which holds the flat-side direction 90 for every m and, for m = 2,
// the tips at 180, both away from the interval's ends.
inline double contact_order(double c, double s, double ends) { return std::hypot(c, s) / ends; }
double contact_direction_deg(double c, double s, int m);

// S2 = |<e^{2 i theta}>| and director angle theta2 in degrees, (-90, 90].
inline double nematic_S2(double c, double s) { return std::hypot(c, s); }
double nematic_theta2_deg(double c, double s);

} // namespace shearjam
