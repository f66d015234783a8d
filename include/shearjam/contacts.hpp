#pragma once
// Contact statistics of one configuration (paper Sec. III B, Figs. 16-25): rattlers, Z without
// rattlers, where on the particle surface contacts and forces sit.
//
// Surface positions are measured in the particle's body frame (spine along +x) and folded to
// the upper half, theta in [0, pi], by the symmetry P(theta) = P(theta + pi). Along the folded
// half-perimeter a point has arc coordinate u = l / Lp in [0, 1/2] (l the arc length from the
// tip at theta = 0, Lp = 2 pi R + 4 A the perimeter); u does not depend on the particle size,
// so small and big particles share one set of bins.
#include <cstdint>
#include <vector>

#include "shearjam/forces.hpp"
#include "shearjam/observables.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

// Bins in arc length over the folded half-perimeter: cap_bins over each quarter end cap
// (uniform in arc length), flat_bins over the flat side (absent for alpha = 0, where disk_bins
// uniform bins cover the half circle). Odd flat_bins/disk_bins put a bin centre at pi/2.
class AngleBins {
public:
  explicit AngleBins(double alpha, int cap_bins = 48, int flat_bins = 17, int disk_bins = 97);
  std::size_t size() const { return u_edges_.size() - 1; }
  const std::vector<double>& u_edges() const { return u_edges_; } // size() + 1, 0 ... 1/2
  std::vector<double> theta_edges() const;                         // polar angle of each edge
  std::size_t bin_of(double u) const;
  // Adds weight w spread uniformly over [u_lo, u_hi] (a point when equal) to hist.
  void spread(double u_lo, double u_hi, double w, double* hist) const;
  std::size_t half_pi_bin() const { return bin_of(0.25); } // theta = pi/2 sits at u = 1/4
  double alpha() const { return alpha_; }
  // Arc coordinate of a folded body-frame surface point (X, Y >= 0) of a particle with cap
  // radius R and spine half-length a.
  static double arc_of(double X, double Y, double a, double R);

private:
  double alpha_;
  std::vector<double> u_edges_;
};

// One end of a contact: where it sits on particle k.
struct ContactEnd {
  std::int32_t k = 0;
  int face = 0;             // +1 / -1: on that flat side (body-frame y > 0 / y < 0); 0: on a cap
  double u_lo = 0, u_hi = 0; // folded arc coordinates; a side-side contact covers [u_lo, u_hi]
  double x_lo = 0, x_hi = 0; // folded body-frame x of that stretch (flat side), else X
  double X = 0, Y = 0;       // folded body-frame surface point (centre of the stretch)
  bool folded = false;       // the point was on the lower half (theta in (pi, 2 pi))
};

// The two ends of a recorded contact (i first). u_i = (cos theta_i, sin theta_i) etc.
void contact_ends(const Particles& p, const ContactRecord& c, ContactEnd out[2]);

// Rattlers by the paper's rule, iterated to a fixed point: fewer than three contacts with
// non-rattlers (a side-side contact counts once here), unless two of them lie on opposite flat
// sides. Returns 1 for rattlers.
std::vector<std::uint8_t> find_rattlers(std::size_t n, const std::vector<ContactRecord>& c,
                                        const std::vector<ContactEnd>& ends);

// Fills the contact fields of a Sample and the per-sample histogram
// hist = [small P | small F | big P | big F], each bins.size() wide: contact weight (a
// side-side contact spread over its stretch) and |F| in each bin, per particle.
void measure_contacts(const Particles& p, const std::vector<ContactRecord>& c,
                      const AngleBins& bins, Sample& out, std::vector<double>& hist);

} // namespace shearjam
