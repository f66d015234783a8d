#include "shearjam/sampler.hpp"

namespace shearjam {

void Sampler::measure(const Particles& p, const Box& box, const ForceTotals& tot,
                      const double* omega, const VelocityGradient& G, double rate_scale, double strain,
                      Sample& out) {
  shearjam::measure(p, box, tot, omega, G, rate_scale, strain, out);
  measure_contacts(p, rec_, bins_, out, hist_);
}

} // namespace shearjam
