#include "shearjam/analysis/rheology.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <random>


namespace shearjam {
namespace {

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

bool in_list(double a, const std::vector<double>& list) {
  for (double v : list)
    if (std::abs(a - v) <= 1e-9 * std::max(1.0, std::abs(v))) return true;
  return false;
}

// Standard deviations of the parameters over bootstrap resamples of the points.
std::vector<double>
bootstrap_sd(std::size_t n, int reps, unsigned long long seed,
             const std::function<FitResult(const std::vector<std::size_t>&)>& refit) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::vector<double>> draws;
  for (int r = 0; r < reps; ++r) {
    std::vector<std::size_t> idx(n);
    for (auto& i : idx) i = pick(rng);
    const FitResult f = refit(idx);
    if (f.ok) draws.push_back(f.p);
  }
  if (draws.size() < 2) return {};
  std::vector<double> sd(draws.front().size(), 0.0);
  for (std::size_t k = 0; k < sd.size(); ++k) {
    double m = 0, s = 0;
    for (const auto& d : draws) m += d[k];
    m /= static_cast<double>(draws.size());
    for (const auto& d : draws) s += (d[k] - m) * (d[k] - m);
    sd[k] = std::sqrt(s / static_cast<double>(draws.size() - 1));
  }
  return sd;
}

template <class T>
std::vector<T> pick(const std::vector<T>& v, const std::vector<std::size_t>& idx) {
  std::vector<T> out;
  for (auto i : idx) out.push_back(v[i]);
  return out;
}

} // namespace

namespace {

// The state points of one (alpha, N): fits never mix system sizes.
struct Group {
  double alpha = 0;
  long long N = 0;
  std::vector<const StatePoint*> pts;
  nlohmann::json tag() const { return {{"alpha", alpha}, {"N", N}}; }
};

bool has(const StatePoint* p, const char* k) {
  const auto it = p->obs.find(k);
  return it != p->obs.end() && std::isfinite(it->second.mean) && std::isfinite(it->second.err) &&
         it->second.err > 0;
}

nlohmann::json tagged(const Group& g, nlohmann::json j) {
  nlohmann::json out = g.tag();
  out.update(j);
  return out;
}

// Herschel-Bulkley at every phi, then phi_J from the yield stresses that are significantly
// positive; every phi left out of the phi_J fits is listed with the reason.
void herschel_bulkley_and_phi_j(const Group& g, const char* quantity, const AnalysisConfig& cfg,
                                nlohmann::json& out) {
  std::map<double, std::vector<const StatePoint*>> by_phi;
  for (const auto* p : g.pts)
    if (has(p, quantity)) by_phi[p->phi].push_back(p);
  std::vector<double> phis, y0s, y0e;
  nlohmann::json excluded = nlohmann::json::array();
  for (const auto& [phi, all] : by_phi) {
    std::vector<double> r, y, e;
    for (const auto* p : all)
      if (p->rate <= cfg.hb_rate_max * (1 + 1e-12)) {
        r.push_back(p->rate);
        y.push_back(p->obs.at(quantity).mean);
        e.push_back(p->obs.at(quantity).err);
      }
    const FitResult f = fit_herschel_bulkley(r, y, e);
    if (!f.ok) {
      excluded.push_back(
          {{"phi", phi},
           {"reason", fmt::format("Herschel-Bulkley fit failed ({} rates <= {:g}): {}", r.size(),
                                  cfg.hb_rate_max, f.reason)}});
      continue;
    }
    const nlohmann::json j = tagged(g, {{"phi", phi},
                                        {"quantity", quantity},
                                        {"y0", f.p[0]},
                                        {"y0_err", f.err[0]},
                                        {"c", f.p[1]},
                                        {"c_err", f.err[1]},
                                        {"n", f.p[2]},
                                        {"n_err", f.err[2]},
                                        {"chi2_dof", f.chi2_dof()},
                                        {"points", r.size()}});
    // Over too narrow a range of rates y0, c and n are degenerate (n -> 0 trades c against
    // y0: seen on real data as y0 = -12.8 +- 5e3 from one decade of rate): not determined.
    const double ymax = *std::max_element(y.begin(), y.end());
    const bool undetermined = !(f.err[2] < f.p[2]) || !(f.err[0] < ymax);
    if (f.p[0] < 0 || undetermined) {
      nlohmann::json rj = j;
      rj["reason"] = undetermined ? "parameters not determined (error of n above n, or of y0 above the data)" : "y0 < 0";
      out["herschel_bulkley_rejected"].push_back(rj);
      excluded.push_back(
          {{"phi", phi},
           {"reason", undetermined
                          ? fmt::format("Herschel-Bulkley parameters not determined by {} rates (n = {:.3g} ± {:.2g}, "
                                        "y0 = {:.3g} ± {:.2g})", r.size(), f.p[2], f.err[2], f.p[0], f.err[0])
                          : fmt::format("yield stress {:.3g} ± {:.2g} < 0", f.p[0], f.err[0])}});
      continue;
    }
    out["herschel_bulkley"].push_back(j);
    if (f.p[0] < cfg.min_significance * f.err[0]) {
      // consistent with zero: a flowing (Newtonian) point, e.g. p0 = 1.5e-7 +- 1.3e-6 with n ~ 1
      excluded.push_back(
          {{"phi", phi},
           {"reason", fmt::format("yield stress {:.3g} ± {:.2g} is not significantly "
                                  "positive (< {:g} errors)",
                                  f.p[0], f.err[0], cfg.min_significance)}});
      continue;
    }
    phis.push_back(phi);
    y0s.push_back(f.p[0]);
    y0e.push_back(f.err[0]);
  }
  auto entry = [&](const char* method, const FitResult& f, nlohmann::json extra) {
    nlohmann::json j = tagged(g, {{"quantity", quantity},
                                  {"method", method},
                                  {"points", phis.size()},
                                  {"used", phis},
                                  {"excluded", excluded}});
    if (f.ok) {
      j.update({{"status", "ok"},
                {"phi_J", f.p[0]},
                {"phi_J_err", f.err[0]},
                {"chi2_dof", f.chi2_dof()}});
      j.update(extra);
    } else {
      j.update({{"status", "failed"}, {"reason", f.reason.empty() ? "no points" : f.reason}});
    }
    return j;
  };
  const FitResult pw = fit_phi_j_power(phis, y0s, y0e);
  nlohmann::json jp = entry(
      "power", pw,
      pw.ok ? nlohmann::json{{"c", pw.p[1]}, {"exponent", pw.p[2]}, {"exponent_err", pw.err[2]}}
            : nlohmann::json::object());
  if (pw.ok && cfg.bootstrap > 0) {
    const auto sd = bootstrap_sd(phis.size(), cfg.bootstrap, cfg.seed, [&](const auto& idx) {
      return fit_phi_j_power(pick(phis, idx), pick(y0s, idx), pick(y0e, idx));
    });
    if (!sd.empty()) jp["phi_J_err_bootstrap"] = sd[0], jp["exponent_err_bootstrap"] = sd[2];
  }
  out["phi_J"].push_back(jp);
  const FitResult qd = fit_phi_j_quadratic(phis, y0s, y0e);
  out["phi_J"].push_back(
      entry("quadratic", qd,
            qd.ok ? nlohmann::json{{"c1", qd.p[1]}, {"c2", qd.p[2]}} : nlohmann::json::object()));
  const FitResult ln = fit_phi_j_linear(phis, y0s, y0e);
  out["phi_J"].push_back(
      entry("linear", ln, ln.ok ? nlohmann::json{{"c", ln.p[1]}} : nlohmann::json::object()));
}

nlohmann::json scaling_entry(const Group& g, double rmax, const FitResult& f, std::size_t n) {
  const double b = f.p[1], y = f.p[2], zn = b + y;
  const double vb = f.cov_at(1, 1), vy = f.cov_at(2, 2), cby = f.cov_at(1, 2);
  // q = y / (b + y), 1/znu = 1 / (b + y): first-order propagation with the covariance
  const double dqb = -y / (zn * zn), dqy = b / (zn * zn), dz = -1.0 / (zn * zn);
  const double q_err = std::sqrt(dqb * dqb * vb + dqy * dqy * vy + 2 * dqb * dqy * cby);
  const double z_err = std::sqrt(dz * dz * (vb + vy + 2 * cby));
  return tagged(g, {{"rate_max", rmax},
                    {"status", "ok"},
                    {"phi_J", f.p[0]},
                    {"phi_J_err", f.err[0]},
                    {"beta", b},
                    {"beta_err", f.err[1]},
                    {"y", y},
                    {"y_err", f.err[2]},
                    {"q", y / zn},
                    {"q_err", q_err},
                    {"one_over_znu", 1.0 / zn},
                    {"one_over_znu_err", z_err},
                    {"chi2_dof", f.chi2_dof()},
                    {"points", n},
                    {"c", std::vector<double>(f.p.begin() + 3, f.p.end())}});
}

// Eq. 31 for each rate_max, and the collapse from the fit nearest collapse_rate_max.
void scaling_and_collapse(const Group& g, const AnalysisConfig& cfg, nlohmann::json& out) {
  nlohmann::json chosen;
  double chosen_d = 1e300;
  for (double rmax : cfg.scaling_rate_max) {
    std::vector<double> phi, rate, p, e;
    for (const auto* s : g.pts)
      if (s->phi >= cfg.phi_min - 1e-12 && s->phi <= cfg.phi_max + 1e-12 &&
          s->rate <= rmax * (1 + 1e-12) && has(s, "p")) {
        phi.push_back(s->phi);
        rate.push_back(s->rate);
        p.push_back(s->obs.at("p").mean);
        e.push_back(s->obs.at("p").err);
      }
    const FitResult f = fit_scaling(phi, rate, p, e, cfg.order);
    if (!f.ok) {
      out["scaling"].push_back(tagged(g, {{"rate_max", rmax},
                                          {"status", "failed"},
                                          {"reason", f.reason},
                                          {"points", phi.size()}}));
      continue;
    }
    nlohmann::json j = scaling_entry(g, rmax, f, phi.size());
    if (cfg.bootstrap > 0) {
      const auto sd = bootstrap_sd(phi.size(), cfg.bootstrap, cfg.seed, [&](const auto& idx) {
        return fit_scaling(pick(phi, idx), pick(rate, idx), pick(p, idx), pick(e, idx), cfg.order);
      });
      if (!sd.empty())
        j["phi_J_err_bootstrap"] = sd[0], j["beta_err_bootstrap"] = sd[1],
        j["y_err_bootstrap"] = sd[2];
    }
    out["scaling"].push_back(j);
    const double d = std::abs(std::log(rmax / cfg.collapse_rate_max));
    if (d < chosen_d) chosen_d = d, chosen = j;
  }
  if (chosen.is_null()) return;
  const double pj = chosen["phi_J"], q = chosen["q"], iz = chosen["one_over_znu"];
  nlohmann::json c = tagged(g, {{"rate_max", chosen["rate_max"]},
                                {"phi_J", pj},
                                {"q", q},
                                {"one_over_znu", iz},
                                {"points", nlohmann::json::array()}});
  for (const auto* s : g.pts)
    if (has(s, "p"))
      c["points"].push_back({{"phi", s->phi},
                             {"rate", s->rate},
                             {"x", (s->phi - pj) / std::pow(s->rate, iz)},
                             {"p_scaled", s->obs.at("p").mean / std::pow(s->rate, q)},
                             {"p_scaled_err", s->obs.at("p").err / std::pow(s->rate, q)}});
  out["collapse"].push_back(c);
}

// phi_J of a group for Z_J: the power-law fit of p0, else the quadratic, else the scaling fit
// used for the collapse.
bool phi_j_of(const Group& g, const nlohmann::json& out, double& pj, double& pj_err,
              std::string& source) {
  auto same = [&](const nlohmann::json& e) { return e["alpha"] == g.alpha && e["N"] == g.N; };
  for (const char* method : {"power", "quadratic"})
    for (const auto& e : out["phi_J"])
      if (same(e) && e["quantity"] == "p" && e["method"] == method && e["status"] == "ok") {
        pj = e["phi_J"], pj_err = e["phi_J_err"],
        source = std::string("herschel_bulkley_") + method;
        return true;
      }
  for (const auto& c : out["collapse"])
    if (same(c))
      for (const auto& f : out["scaling"])
        if (same(f) && f["status"] == "ok" && f["rate_max"] == c["rate_max"]) {
          pj = f["phi_J"], pj_err = f["phi_J_err"], source = "scaling";
          return true;
        }
  return false;
}

// Z without rattlers and the contact-type fractions at one rate, linearly interpolated to phi_J;
// the errors include phi_J's. rank 0 is the smallest rate, 1 the next (the paper's open symbols).
void z_j_at(const Group& g, double rate, int rank, double pj, double pj_err,
            const std::string& source, nlohmann::json& out) {
  std::vector<const StatePoint*> at;
  for (const auto* s : g.pts)
    if (s->rate == rate && has(s, "Z_no_rattlers")) at.push_back(s);
  std::sort(at.begin(), at.end(), [](auto* a, auto* b) { return a->phi < b->phi; });
  for (std::size_t k = 0; k + 1 < at.size(); ++k) {
    const StatePoint *a = at[k], *b = at[k + 1];
    if (!(a->phi <= pj && pj <= b->phi)) continue;
    const double t = (pj - a->phi) / (b->phi - a->phi);
    nlohmann::json j = tagged(g, {{"rate", rate},
                                  {"rate_rank", rank},
                                  {"phi_J", pj},
                                  {"phi_J_err", pj_err},
                                  {"phi_J_source", source},
                                  {"phi_between", {a->phi, b->phi}}});
    for (const char* key : {"Z_no_rattlers", "frac_side_side", "frac_tip_side", "frac_tip_tip",
                            "Z_side_once", "rattler_fraction"}) {
      if (!a->obs.count(key) || !b->obs.count(key)) continue;
      const Measured &ma = a->obs.at(key), &mb = b->obs.at(key);
      const double v = (1 - t) * ma.mean + t * mb.mean;
      const double slope = (mb.mean - ma.mean) / (b->phi - a->phi);
      const double e = std::sqrt((1 - t) * (1 - t) * ma.err * ma.err + t * t * mb.err * mb.err +
                                 slope * slope * pj_err * pj_err);
      const std::string name = std::string(key) == "Z_no_rattlers" ? "Z_J" : key;
      j[name] = num(v);
      j[name + "_err"] = num(e);
    }
    out["Z_J"].push_back(j);
    return;
  }
}

void z_j(const Group& g, const AnalysisConfig& cfg, nlohmann::json& out) {
  double pj = 0, pj_err = 0;
  std::string source;
  bool known = false;
  for (std::size_t k = 0; k < cfg.zj_alpha.size(); ++k)
    if (in_list(g.alpha, {cfg.zj_alpha[k]})) {
      pj = cfg.zj_phi[k], pj_err = cfg.zj_phi_err.empty() ? 0.0 : cfg.zj_phi_err[k],
      source = "config";
      known = true;
    }
  if (!known && !phi_j_of(g, out, pj, pj_err, source)) return;
  std::vector<double> rates;
  for (const auto* s : g.pts)
    if (has(s, "Z_no_rattlers") && std::find(rates.begin(), rates.end(), s->rate) == rates.end())
      rates.push_back(s->rate);
  std::sort(rates.begin(), rates.end());
  for (int rank = 0; rank < 2 && rank < static_cast<int>(rates.size()); ++rank)
    z_j_at(g, rates[rank], rank, pj, pj_err, source, out);
}

} // namespace

nlohmann::json analyze_points(const std::vector<StatePoint>& points, const AnalysisConfig& cfg) {
  nlohmann::json out = {{"herschel_bulkley", nlohmann::json::array()},
                        {"herschel_bulkley_rejected", nlohmann::json::array()},
                        {"phi_J", nlohmann::json::array()},
                        {"scaling", nlohmann::json::array()},
                        {"collapse", nlohmann::json::array()},
                        {"Z_J", nlohmann::json::array()}};
  std::map<std::pair<double, long long>, Group> groups;
  for (const auto& p : points) {
    Group& g = groups[{p.alpha, p.N}];
    g.alpha = p.alpha, g.N = p.N;
    g.pts.push_back(&p);
  }
  for (const auto& [key, g] : groups) {
    for (const char* quantity : {"p", "sigma"}) herschel_bulkley_and_phi_j(g, quantity, cfg, out);
    if (in_list(g.alpha, cfg.scaling_alpha)) scaling_and_collapse(g, cfg, out);
    z_j(g, cfg, out);
  }
  return out;
}

} // namespace shearjam
