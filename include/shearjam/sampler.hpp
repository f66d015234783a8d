#pragma once
// Sampling, out of the integrator: Heun (integrator.hpp) hands the first stage of a sampled
// step — the pair loop's totals, the contacts it recorded here, the angular velocities — to a
// Sampler, which turns them into a Sample (observables.hpp) and the per-sample contact-angle
// histogram (contacts.hpp). The sampler owns the contact records and the histogram; the
// integrator only integrates.
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/contacts.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/observables.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

class Sampler {
public:
  // Contact-angle bins for asphericity alpha.
  explicit Sampler(double alpha = 0.0) : bins_(alpha) {}

  // Where the pair loop records the contacts of a sampled evaluation (cleared by it).
  std::vector<ContactRecord>* records() { return &rec_; }

  // The Sample of the configuration whose pair-loop totals are tot (contacts in records()) and
  // whose angular velocities (Eq. 19, same configuration) are omega; G is the host velocity
  // gradient (1/t0).
  void measure(const Particles& p, const Box& box, const ForceTotals& tot, const double* omega,
               const VelocityGradient& G, double rate_scale, double strain, Sample& out);

  const AngleBins& angle_bins() const { return bins_; }
  // The contact-angle histogram and the contacts of the last sampled configuration.
  const std::vector<double>& histogram() const { return hist_; }
  const std::vector<ContactRecord>& contacts() const { return rec_; }

private:
  AngleBins bins_;
  std::vector<ContactRecord> rec_;
  std::vector<double> hist_;
};

} // namespace shearjam
