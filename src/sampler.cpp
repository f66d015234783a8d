#include "shearjam/sampler.hpp"

namespace shearjam {

void Sampler::measure(const Particles& p, const Box& box, const ForceTotals& tot,
                      const double* omega, double rate, double strain, Sample& out) {
  shearjam::measure(p, box, tot, omega, rate, strain, out);
  measure_contacts(p, rec_, bins_, out, hist_);
}

} // namespace shearjam
