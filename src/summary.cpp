#include "shearjam/summary.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "shearjam/statistics.hpp"
#include "shearjam/version.hpp"

namespace shearjam {
namespace {

nlohmann::json entry(const ErrorEstimate& e) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"mean", num(e.mean)},
          {"err", num(e.err)},
          {"blocks", e.blocks},
          {"converged", e.converged}};
}

} // namespace

nlohmann::json steady_state_observables(const std::vector<Sample>& samples, double discard,
                                        double rate) {
  std::vector<Sample> ss;
  for (const auto& s : samples)
    if (s.strain > discard) ss.push_back(s);
  const std::size_t n = ss.size();
  auto col = [&](auto get) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = get(ss[i]);
    return v;
  };
  const auto pxx = col([](const Sample& s) { return s.p_el[0] + s.p_dis[0]; });
  const auto pxy = col([](const Sample& s) { return s.p_el[1] + s.p_dis[1]; });
  const auto pyx = col([](const Sample& s) { return s.p_el[2] + s.p_dis[2]; });
  const auto pyy = col([](const Sample& s) { return s.p_el[3] + s.p_dis[3]; });
  const auto pel = col([](const Sample& s) { return 0.5 * (s.p_el[0] + s.p_el[3]); });
  const auto pdis = col([](const Sample& s) { return 0.5 * (s.p_dis[0] + s.p_dis[3]); });
  const auto energy = col([](const Sample& s) { return s.energy; });
  const auto Z = col([](const Sample& s) { return s.Z; });
  const auto nc = col([](const Sample& s) { return s.nematic_c; });
  const auto ns = col([](const Sample& s) { return s.nematic_s; });
  const auto S2 = col([](const Sample& s) { return nematic_S2(s.nematic_c, s.nematic_s); });
  const auto rot = col([](const Sample& s) { return s.rotation_rate; });

  nlohmann::json out;
  // Block length for the derived quantities: the longest plateau block of their inputs.
  std::size_t bs = 1;
  bool tensor_converged = true;
  for (const auto* v : {&pxx, &pxy, &pyy}) {
    const ErrorEstimate e = blocked_mean(*v);
    bs = std::max(bs, e.block_size);
    tensor_converged = tensor_converged && e.converged;
  }
  const std::vector<std::span<const double>> tensor = {pxx, pxy, pyx, pyy};
  auto derived = [&](const char* name, double StressDerived::*field) {
    ErrorEstimate e = jackknife(tensor, bs, [&](const std::vector<double>& m) {
      const double pt[4] = {m[0], m[1], m[2], m[3]};
      return derive_stress(pt, rate).*field;
    });
    e.converged = tensor_converged;
    out[name] = entry(e);
  };
  derived("p", &StressDerived::p);
  derived("sigma", &StressDerived::sigma);
  derived("sigma_xy", &StressDerived::sigma_xy);
  derived("N1", &StressDerived::N1);
  derived("theta_minus_deg", &StressDerived::theta_minus_deg);
  derived("eta", &StressDerived::eta);
  derived("eta_p", &StressDerived::eta_p);
  derived("mu", &StressDerived::mu);
  derived("J", &StressDerived::J);
  out["p_el"] = entry(blocked_mean(pel));
  out["p_dis"] = entry(blocked_mean(pdis));
  out["energy"] = entry(blocked_mean(energy));
  out["Z"] = entry(blocked_mean(Z));
  out["S2"] = entry(blocked_mean(S2));
  const auto ec = blocked_mean(nc), es = blocked_mean(ns);
  ErrorEstimate t2 = jackknife({nc, ns}, std::max(ec.block_size, es.block_size),
                               [](const std::vector<double>& m) { return nematic_theta2_deg(m[0], m[1]); });
  t2.converged = ec.converged && es.converged;
  out["theta2_deg"] = entry(t2);
  out["rotation_rate"] = entry(blocked_mean(rot));
  return out;
}

nlohmann::json make_summary(const Config& c, const std::vector<Sample>& samples,
                            double sample_every, const Performance& perf) {
  std::size_t used = 0;
  for (const auto& s : samples) used += s.strain > c.shear.discard;
  const double total = samples.empty() ? 0.0 : samples.back().strain;
  nlohmann::json j;
  j["version"] = kVersion;
  j["config"] = to_json(c);
  j["strain"] = {{"total", total},
                 {"discard", c.shear.discard},
                 {"samples", used},
                 {"sample_every", sample_every}};
  j["observables"] = steady_state_observables(samples, c.shear.discard, c.shear.rate);
  j["performance"] = {{"steps", perf.steps},
                      {"wall_seconds", perf.wall_seconds},
                      {"steps_per_second",
                       perf.wall_seconds > 0 ? static_cast<double>(perf.steps) / perf.wall_seconds : 0.0},
                      {"threads", perf.threads},
                      {"neighbor_builds", perf.neighbor_builds}};
  return j;
}

} // namespace shearjam
