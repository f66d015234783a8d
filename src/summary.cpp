#include "shearjam/summary.hpp"

#include <algorithm>
#include <cmath>
#include <span>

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

  // Contact statistics: ratios of averaged per-particle sums, errors by jackknife.
  const auto nonr = col([](const Sample& s) { return s.nonrattlers; });
  const auto znr = col([](const Sample& s) { return s.z_nr; });
  const auto znr1 = col([](const Sample& s) { return s.z_nr_once; });
  const auto ends = col([](const Sample& s) { return s.ends; });
  const auto flat = col([](const Sample& s) { return s.ends_flat; });
  const auto ctt = col([](const Sample& s) { return s.contacts[0]; });
  const auto cts = col([](const Sample& s) { return s.contacts[1]; });
  const auto css = col([](const Sample& s) { return s.contacts[2]; });
  std::vector<std::vector<double>> cm(3), sm(3);
  for (int m = 0; m < 3; ++m) {
    cm[m] = col([m](const Sample& s) { return s.cos_m[m]; });
    sm[m] = col([m](const Sample& s) { return s.sin_m[m]; });
  }
  auto ratio = [&](const char* name, const std::vector<std::span<const double>>& in,
                   const std::function<double(const std::vector<double>&)>& f) {
    std::size_t b = 1;
    bool conv = true;
    for (const auto& v : in) {
      const ErrorEstimate e = blocked_mean(v);
      b = std::max(b, e.block_size);
      conv = conv && e.converged;
    }
    ErrorEstimate e = jackknife(in, b, f);
    e.converged = conv;
    out[name] = entry(e);
  };
  ratio("Z_no_rattlers", {znr, nonr}, [](const auto& m) { return m[0] / m[1]; });
  ratio("Z_side_once", {znr1, nonr}, [](const auto& m) { return m[0] / m[1]; });
  ratio("rattler_fraction", {nonr}, [](const auto& m) { return 1.0 - m[0]; });
  // Contact types, side-side with double weight (Fig. 18); all contacts, rattlers included.
  auto frac = [](int k) {
    return [k](const std::vector<double>& m) {
      const double w[3] = {m[0], m[1], 2.0 * m[2]};
      return w[k] / (w[0] + w[1] + w[2]);
    };
  };
  ratio("frac_tip_tip", {ctt, cts, css}, frac(0));
  ratio("frac_tip_side", {ctt, cts, css}, frac(1));
  ratio("frac_side_side", {ctt, cts, css}, frac(2));
  ratio("P_side", {flat, ends}, [](const auto& m) { return m[0] / m[1]; });
  const char* c_name[3] = {"C2", "C4", "C6"};
  const char* t_name[3] = {"theta_c2_deg", "theta_c4_deg", "theta_c6_deg"};
  for (int m = 0; m < 3; ++m) {
    const int order = 2 * (m + 1);
    ratio(c_name[m], {cm[m], sm[m], ends},
          [](const auto& v) { return contact_order(v[0], v[1], v[2]); });
    // An angle modulo P: jackknife its deviation from the full estimate, wrapped to (-P/2, P/2].
    const double period = 360.0 / order;
    const double t0 = contact_direction_deg(mean_of(cm[m]), mean_of(sm[m]), order);
    ratio(t_name[m], {cm[m], sm[m]}, [order, period, t0](const auto& v) {
      double d = contact_direction_deg(v[0], v[1], order) - t0;
      d -= period * std::round(d / period);
      return t0 + d;
    });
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
