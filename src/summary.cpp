#include "shearjam/summary.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "shearjam/observable_table.hpp"
#include "shearjam/statistics.hpp"
#include <functional>
#include "shearjam/version.hpp"

namespace shearjam {
namespace {

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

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
  nlohmann::json out;
  using E = ObservableRow::Estimate;
  for (const ObservableRow& row : observable_table()) {
    if (row.estimate == E::None) continue;
    if (row.estimate == E::Mean) {
      std::vector<double> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = observable_value(row, ss[i], rate);
      out[row.name] = entry(blocked_mean(v));
      continue;
    }
    // Function or Angle: a function of the inputs' means, jackknifed over blocks of the
    // largest plateau block of the inputs that set it.
    std::vector<std::vector<double>> in(row.inputs.size(), std::vector<double>(n));
    for (std::size_t k = 0; k < in.size(); ++k)
      for (std::size_t i = 0; i < n; ++i) in[k][i] = row.inputs[k](ss[i]);
    const std::size_t nblock = row.block_inputs ? row.block_inputs : in.size();
    std::size_t bs = 1;
    bool converged = true;
    for (std::size_t k = 0; k < nblock; ++k) {
      const ErrorEstimate e = blocked_mean(in[k]);
      bs = std::max(bs, e.block_size);
      converged = converged && e.converged;
    }
    const std::vector<std::span<const double>> spans(in.begin(), in.end());
    std::function<double(const std::vector<double>&)> f = [&row, rate](const auto& m) {
      return row.value(m.data(), rate);
    };
    if (row.estimate == E::Angle) {
      std::vector<double> full(in.size());
      for (std::size_t k = 0; k < in.size(); ++k) full[k] = mean_of(in[k]);
      const double t0 = row.value(full.data(), rate), period = row.period;
      f = [&row, rate, t0, period](const auto& m) {
        double d = row.value(m.data(), rate) - t0;
        d -= period * std::round(d / period);
        return t0 + d;
      };
    }
    ErrorEstimate e = jackknife(spans, bs, f);
    e.converged = converged;
    out[row.name] = entry(e);
  }
  return out;
}

nlohmann::json contact_angle_block(const AngleHistogram& angles, const AngleBins& bins,
                                   const AngleHistogram::Result& r) {
  auto arr = [](const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json());
    return a;
  };
  return {{"theta_edges", arr(bins.theta_edges())}, {"u_edges", arr(bins.u_edges())},
          {"P", arr(r.P[2])},          {"P_err", arr(r.P_err[2])},
          {"R", arr(r.R[2])},          {"R_err", arr(r.R_err[2])},
          {"P_small", arr(r.P[0])},    {"P_big", arr(r.P[1])},
          {"samples", angles.samples()}, {"converged", r.converged}};
}

nlohmann::json make_summary(const Config& c, const std::vector<Sample>& samples,
                            double sample_every, const Performance& perf,
                            const AngleHistogram& angles, const AngleBins& bins) {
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
  const auto r = angles.result(bins);
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  j["observables"]["R_half_pi"] = {{"mean", num(r.R_half_pi)}, {"err", num(r.R_half_pi_err)},
                                   {"blocks", angles.samples()}, {"converged", r.converged}};
  j["contact_angle"] = contact_angle_block(angles, bins, r);
  j["performance"] = {{"steps", perf.steps},
                      {"wall_seconds", perf.wall_seconds},
                      {"steps_per_second",
                       perf.wall_seconds > 0 ? static_cast<double>(perf.steps) / perf.wall_seconds : 0.0},
                      {"threads", perf.threads},
                      {"neighbor_builds", perf.neighbor_builds}};
  return j;
}

} // namespace shearjam
