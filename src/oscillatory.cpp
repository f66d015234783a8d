#include "shearjam/oscillatory.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "shearjam/statistics.hpp"
#include "shearjam/summary.hpp"
#include "shearjam/trig.hpp"

namespace shearjam {

Harmonic harmonic(const double* y, std::size_t M, int n) {
  Harmonic h;
  for (std::size_t m = 0; m < M; ++m) {
    // phase of the sample at the end of step (m+1) M' of a period, reduced exactly
    const std::size_t k = (static_cast<std::size_t>(n) * (m + 1)) % M;
    double s, c;
    sin_cos(2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(M), s, c);
    h.a += y[m] * s;
    h.b += y[m] * c;
  }
  h.a *= 2.0 / static_cast<double>(M);
  h.b *= 2.0 / static_cast<double>(M);
  return h;
}

namespace {

double sigma_xy(const Sample& s, double rate_scale) {
  double pt[4];
  for (int k = 0; k < 4; ++k) pt[k] = s.p_el[k] + s.p_dis[k];
  return derive_stress(pt, rate_scale).sigma_xy;
}

nlohmann::json estimate(const std::vector<double>& v) {
  if (v.empty()) return {{"mean", nullptr}, {"err", nullptr}, {"cycles", 0}, {"converged", false}};
  const ErrorEstimate e = blocked_mean(v);
  return {{"mean", e.mean}, {"err", e.err}, {"cycles", v.size()}, {"converged", e.converged}};
}

} // namespace

nlohmann::json oscillatory_block(const Config& c, const Schedule& sch,
                                 const std::vector<Sample>& samples) {
  const auto M = static_cast<std::size_t>(c.shear.samples_per_cycle);
  const double g0 = c.shear.amplitude;
  std::vector<double> gp, gpp, i3, i5, y(M);
  // sample k is taken at step (k+1) every; period q holds samples q M .. q M + M - 1
  const std::size_t first = static_cast<std::size_t>(c.shear.discard_cycles) * M;
  for (std::size_t q0 = first; q0 + M <= samples.size(); q0 += M) {
    for (std::size_t m = 0; m < M; ++m) y[m] = sigma_xy(samples[q0 + m], sch.rate_scale);
    const Harmonic h1 = harmonic(y.data(), M, 1), h3 = harmonic(y.data(), M, 3),
                   h5 = harmonic(y.data(), M, 5);
    const double c1 = std::hypot(h1.a, h1.b);
    gp.push_back(h1.a / g0);
    gpp.push_back(h1.b / g0);
    i3.push_back(std::hypot(h3.a, h3.b) / c1);
    i5.push_back(std::hypot(h5.a, h5.b) / c1);
  }
  const double omega = 2.0 * std::numbers::pi / c.shear.period;
  return {{"omega", omega},
          {"amplitude", g0},
          {"G_prime", estimate(gp)},
          {"G_double_prime", estimate(gpp)},
          {"I3_over_I1", estimate(i3)},
          {"I5_over_I1", estimate(i5)}};
}

void add_oscillatory_summary(const Config& c, const Schedule& sch,
                             const std::vector<Sample>& samples, nlohmann::json& j) {
  std::vector<Sample> steady;
  for (std::size_t k = 0; k < samples.size(); ++k)
    if (sch.averaged(k, samples[k].strain)) steady.push_back(samples[k]);
  // R_half_pi (from the contact-angle histogram, already restricted to the steady periods)
  // is kept; everything else is averaged over the steady periods.
  nlohmann::json obs =
      steady_state_observables(steady, -std::numeric_limits<double>::infinity(), sch.rate_scale);
  obs["R_half_pi"] = j["observables"]["R_half_pi"];
  j["observables"] = obs;
  j.erase("strain");
  j["cycles"] = {{"total", static_cast<double>(samples.size()) /
                               static_cast<double>(c.shear.samples_per_cycle)},
                 {"discard", c.shear.discard_cycles},
                 {"samples", steady.size()},
                 {"samples_per_cycle", c.shear.samples_per_cycle}};
  j["oscillatory"] = oscillatory_block(c, sch, samples);
}

} // namespace shearjam
