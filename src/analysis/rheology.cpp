#include "shearjam/analysis/rheology.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <gsl/gsl_multifit.h>
#include <map>
#include <memory>
#include <random>
#include <toml++/toml.h>

#include "shearjam/config.hpp"

namespace shearjam {
namespace {

// Weighted linear least squares: coefficients b minimising sum w_i (y_i - sum_k A_ik b_k)^2.
std::vector<double> linear_fit(const std::vector<std::vector<double>>& A, const std::vector<double>& y,
                               const std::vector<double>& w) {
  const std::size_t n = y.size(), m = A.empty() ? 0 : A.front().size();
  if (n < m || m == 0) return {};
  std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> X(gsl_matrix_alloc(n, m), gsl_matrix_free);
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> Y(gsl_vector_alloc(n), gsl_vector_free),
      W(gsl_vector_alloc(n), gsl_vector_free), B(gsl_vector_alloc(m), gsl_vector_free);
  std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> C(gsl_matrix_alloc(m, m), gsl_matrix_free);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < m; ++k) gsl_matrix_set(X.get(), i, k, A[i][k]);
    gsl_vector_set(Y.get(), i, y[i]);
    gsl_vector_set(W.get(), i, w[i]);
  }
  std::unique_ptr<gsl_multifit_linear_workspace, decltype(&gsl_multifit_linear_free)> ws(
      gsl_multifit_linear_alloc(n, m), gsl_multifit_linear_free);
  double chi2 = 0;
  if (gsl_multifit_wlinear(X.get(), W.get(), Y.get(), B.get(), C.get(), &chi2, ws.get()) != 0) return {};
  std::vector<double> b(m);
  for (std::size_t k = 0; k < m; ++k) b[k] = gsl_vector_get(B.get(), k);
  return b;
}

std::vector<double> inv_var(const std::vector<double>& err) {
  std::vector<double> w(err.size());
  for (std::size_t i = 0; i < err.size(); ++i) w[i] = 1.0 / (err[i] * err[i]);
  return w;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

bool in_list(double a, const std::vector<double>& list) {
  for (double v : list)
    if (std::abs(a - v) <= 1e-9 * std::max(1.0, std::abs(v))) return true;
  return false;
}

// Standard deviations of the parameters over bootstrap resamples of the points.
std::vector<double> bootstrap_sd(std::size_t n, int reps, unsigned long long seed,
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

template <class T> std::vector<T> pick(const std::vector<T>& v, const std::vector<std::size_t>& idx) {
  std::vector<T> out;
  for (auto i : idx) out.push_back(v[i]);
  return out;
}

} // namespace

AnalysisConfig parse_analysis_config(const std::string& text, const std::string& source) {
  AnalysisConfig c;
  toml::table t;
  try {
    t = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("analysis config: {}: TOML syntax error at line {}: {}", source,
                                  e.source().begin.line, e.description()));
  }
  auto number = [&](const toml::node& n, const std::string& key) {
    if (auto i = n.as_integer()) return static_cast<double>(i->get());
    if (auto f = n.as_floating_point(); f && std::isfinite(f->get())) return f->get();
    throw ConfigError(fmt::format("analysis config: {} must be a finite number", key));
  };
  auto numbers = [&](const toml::node& n, const std::string& key) {
    std::vector<double> v;
    if (const auto* a = n.as_array()) {
      for (const auto& e : *a) v.push_back(number(e, key));
    } else {
      v.push_back(number(n, key));
    }
    return v;
  };
  for (auto&& [sk, sv] : t) {
    const std::string sec(sk.str());
    const toml::table* st = sv.as_table();
    if (!st || (sec != "herschel_bulkley" && sec != "scaling"))
      throw ConfigError(fmt::format("analysis config: unknown section [{}] (allowed: herschel_bulkley, scaling)", sec));
    for (auto&& [kk, kv] : *st) {
      const std::string key = sec + "." + std::string(kk.str());
      if (key == "herschel_bulkley.rate_max") c.hb_rate_max = number(kv, key);
      else if (key == "scaling.alpha") c.scaling_alpha = numbers(kv, key);
      else if (key == "scaling.phi_min") c.phi_min = number(kv, key);
      else if (key == "scaling.phi_max") c.phi_max = number(kv, key);
      else if (key == "scaling.rate_max") c.scaling_rate_max = numbers(kv, key);
      else if (key == "scaling.order") c.order = static_cast<int>(number(kv, key));
      else if (key == "scaling.collapse_rate_max") c.collapse_rate_max = number(kv, key);
      else
        throw ConfigError(fmt::format("analysis config: unknown key {} (allowed: herschel_bulkley.rate_max, "
                                      "scaling.alpha, phi_min, phi_max, rate_max, order, collapse_rate_max)", key));
    }
  }
  if (!(c.hb_rate_max > 0)) throw ConfigError("analysis config: herschel_bulkley.rate_max must be > 0");
  if (!(c.phi_min < c.phi_max)) throw ConfigError("analysis config: scaling.phi_min must be < scaling.phi_max");
  if (c.order < 0 || c.order > 8) throw ConfigError("analysis config: scaling.order must be in 0..8");
  for (double r : c.scaling_rate_max)
    if (!(r > 0)) throw ConfigError("analysis config: scaling.rate_max values must be > 0");
  return c;
}

FitResult fit_herschel_bulkley(const std::vector<double>& rate, const std::vector<double>& y,
                               const std::vector<double>& err) {
  const auto w = inv_var(err);
  std::vector<std::vector<double>> starts;
  for (double n = 0.1; n < 1.25; n += 0.1) {
    std::vector<std::vector<double>> A;
    for (double r : rate) A.push_back({1.0, std::pow(r, n)});
    const auto b = linear_fit(A, y, w);
    if (b.size() == 2) starts.push_back({b[0], b[1], n});
  }
  return weighted_fit(rate.size(), y, err,
                      [&](const std::vector<double>& q, std::size_t i) { return q[0] + q[1] * std::pow(rate[i], q[2]); },
                      starts);
}

namespace {
std::vector<double> phi_j_candidates(const std::vector<double>& phi) {
  const double lo = *std::min_element(phi.begin(), phi.end());
  std::vector<double> c;
  for (double d : {0.0005, 0.002, 0.005, 0.01, 0.02, 0.04}) c.push_back(lo - d);
  return c;
}
} // namespace

FitResult fit_phi_j_power(const std::vector<double>& phi, const std::vector<double>& y0,
                          const std::vector<double>& err) {
  if (phi.empty()) return {};
  const auto w = inv_var(err);
  std::vector<std::vector<double>> starts;
  for (double pj : phi_j_candidates(phi))
    for (double yb : {0.7, 1.0, 1.4}) {
      std::vector<std::vector<double>> A;
      for (double f : phi) A.push_back({std::pow(f - pj, yb)});
      const auto b = linear_fit(A, y0, w);
      if (b.size() == 1) starts.push_back({pj, b[0], yb});
    }
  return weighted_fit(phi.size(), y0, err,
                      [&](const std::vector<double>& q, std::size_t i) {
                        const double d = phi[i] - q[0];
                        return d > 0 ? q[1] * std::pow(d, q[2]) : std::nan("");
                      },
                      starts);
}

FitResult fit_phi_j_quadratic(const std::vector<double>& phi, const std::vector<double>& y0,
                              const std::vector<double>& err) {
  if (phi.empty()) return {};
  const auto w = inv_var(err);
  std::vector<std::vector<double>> starts;
  for (double pj : phi_j_candidates(phi)) {
    std::vector<std::vector<double>> A;
    for (double f : phi) A.push_back({f - pj, (f - pj) * (f - pj)});
    const auto b = linear_fit(A, y0, w);
    if (b.size() == 2) starts.push_back({pj, b[0], b[1]});
  }
  const ModelFn model = [&](const std::vector<double>& q, std::size_t i) {
    const double d = phi[i] - q[0];
    return q[1] * d + q[2] * d * d;
  };
  FitResult f = weighted_fit(phi.size(), y0, err, model, starts);
  if (!f.ok || f.p[2] == 0.0) return f;
  // The fitted parabola has two roots with the same chi2; phi_J is the one just below the
  // data (the largest root not above the smallest phi). Refit from it for its errors.
  const double lo = *std::min_element(phi.begin(), phi.end());
  const double other = f.p[0] - f.p[1] / f.p[2];
  const bool use_other = other <= lo + 1e-12 && (f.p[0] > lo + 1e-12 || other > f.p[0]);
  if (!use_other) return f;
  const double c1 = f.p[1] + 2.0 * f.p[2] * (other - f.p[0]);
  FitResult g = weighted_fit(phi.size(), y0, err, model, {{other, c1, f.p[2]}});
  return g.ok ? g : f;
}

FitResult fit_scaling(const std::vector<double>& phi, const std::vector<double>& rate,
                      const std::vector<double>& p, const std::vector<double>& err, int order) {
  const std::size_t n = phi.size(), nc = static_cast<std::size_t>(order) + 1;
  FitResult fail;
  if (n < nc + 6) { // at least 3 degrees of freedom
    fail.reason = fmt::format("too few points ({} for {} parameters; at least {} needed)", n, nc + 3, nc + 6);
    return fail;
  }
  auto model = [&](const std::vector<double>& q, std::size_t i) {
    const double znu = q[1] + q[2];
    if (!(znu > 0)) return std::nan("");
    const double x = (phi[i] - q[0]) / std::pow(rate[i], 1.0 / znu);
    double lg = 0, xk = 1;
    for (std::size_t k = 0; k < nc; ++k, xk *= x) lg += q[3 + k] * xk;
    return std::pow(rate[i], q[2] / znu) * std::exp(lg);
  };
  const double lo = *std::min_element(phi.begin(), phi.end()), hi = *std::max_element(phi.begin(), phi.end());
  std::vector<FitResult> fits;
  for (int a = 0; a < 5; ++a) {
    const double pj = lo + (hi - lo) * (0.1 + 0.2 * a);
    for (double beta : {2.0, 3.0, 4.0})
      for (double y : {0.6, 1.0, 1.4}) {
        // ln g from a weighted linear fit of ln p - q ln rate in powers of x
        const double znu = beta + y, q = y / znu;
        std::vector<std::vector<double>> A;
        std::vector<double> ly, w;
        for (std::size_t i = 0; i < n; ++i) {
          const double x = (phi[i] - pj) / std::pow(rate[i], 1.0 / znu);
          std::vector<double> row;
          double xk = 1;
          for (std::size_t k = 0; k < nc; ++k, xk *= x) row.push_back(xk);
          A.push_back(row);
          ly.push_back(std::log(p[i]) - q * std::log(rate[i]));
          w.push_back(p[i] * p[i] / (err[i] * err[i]));
        }
        const auto c = linear_fit(A, ly, w);
        if (c.size() != nc) continue;
        std::vector<double> s = {pj, beta, y};
        s.insert(s.end(), c.begin(), c.end());
        FitResult f = weighted_fit(n, p, err, model, {s});
        if (f.ok) fits.push_back(f);
      }
  }
  if (fits.empty()) {
    fail.reason = "no start converged to a determined fit";
    return fail;
  }
  std::sort(fits.begin(), fits.end(), [](const FitResult& a, const FitResult& b) { return a.chi2 < b.chi2; });
  const FitResult& best = fits.front();
  if (!(best.p[1] > 0) || !(best.p[2] > 0)) {
    fail.reason = fmt::format("unphysical best fit (beta = {:.3g}, y = {:.3g})", best.p[1], best.p[2]);
    return fail;
  }
  if (best.p[0] < lo - 0.05 || best.p[0] > hi + 0.05) {
    fail.reason = fmt::format("phi_J = {:.4f} far outside the data [{}, {}]", best.p[0], lo, hi);
    return fail;
  }
  if (best.err[0] > hi - lo || best.err[1] > best.p[1] || best.err[2] > best.p[2]) {
    fail.reason = fmt::format("parameters not determined by the data (phi_J = {:.4f} +- {:.2g}, beta = "
                              "{:.3g} +- {:.2g}, y = {:.3g} +- {:.2g})",
                              best.p[0], best.err[0], best.p[1], best.err[1], best.p[2], best.err[2]);
    return fail;
  }
  for (const auto& f : fits)
    if (f.chi2 <= best.chi2 + 1.0 && std::abs(f.p[0] - best.p[0]) > 3.0 * best.err[0]) {
      fail.reason = fmt::format("ambiguous: fits of equal chi2 give phi_J = {:.5f} and {:.5f}", best.p[0], f.p[0]);
      return fail;
    }
  return best;
}

nlohmann::json analyze_points(const std::vector<StatePoint>& points, const AnalysisConfig& cfg) {
  nlohmann::json out = {{"herschel_bulkley", nlohmann::json::array()},
                        {"herschel_bulkley_rejected", nlohmann::json::array()},
                        {"phi_J", nlohmann::json::array()},
                        {"scaling", nlohmann::json::array()},
                        {"collapse", nlohmann::json::array()},
                        {"Z_J", nlohmann::json::array()}};
  std::map<double, std::vector<const StatePoint*>> by_alpha;
  for (const auto& p : points) by_alpha[p.alpha].push_back(&p);
  auto has = [](const StatePoint* p, const char* k) {
    const auto it = p->obs.find(k);
    return it != p->obs.end() && std::isfinite(it->second.mean) && std::isfinite(it->second.err) && it->second.err > 0;
  };
  for (const auto& [alpha, pts] : by_alpha) {
    // 1. Herschel-Bulkley at each phi, 2. phi_J from the yield stresses
    for (const char* quantity : {"p", "sigma"}) {
      std::map<double, std::vector<const StatePoint*>> by_phi;
      for (const auto* p : pts)
        if (p->rate <= cfg.hb_rate_max * (1 + 1e-12) && has(p, quantity)) by_phi[p->phi].push_back(p);
      std::vector<double> phis, y0s, y0e;
      for (const auto& [phi, ps] : by_phi) {
        std::vector<double> r, y, e;
        for (const auto* p : ps) {
          r.push_back(p->rate);
          y.push_back(p->obs.at(quantity).mean);
          e.push_back(p->obs.at(quantity).err);
        }
        const FitResult f = fit_herschel_bulkley(r, y, e);
        if (!f.ok) continue;
        nlohmann::json j = {{"alpha", alpha}, {"phi", phi}, {"quantity", quantity},
                            {"y0", f.p[0]}, {"y0_err", f.err[0]}, {"c", f.p[1]}, {"c_err", f.err[1]},
                            {"n", f.p[2]}, {"n_err", f.err[2]}, {"chi2_dof", f.chi2_dof()},
                            {"points", r.size()}};
        if (f.p[0] >= 0) {
          out["herschel_bulkley"].push_back(j);
          phis.push_back(phi);
          y0s.push_back(f.p[0]);
          y0e.push_back(f.err[0]);
        } else {
          out["herschel_bulkley_rejected"].push_back(j);
        }
      }
      const FitResult pw = fit_phi_j_power(phis, y0s, y0e);
      if (pw.ok) {
        nlohmann::json j = {{"alpha", alpha}, {"quantity", quantity}, {"method", "power"},
                            {"phi_J", pw.p[0]}, {"phi_J_err", pw.err[0]}, {"c", pw.p[1]},
                            {"exponent", pw.p[2]}, {"exponent_err", pw.err[2]},
                            {"chi2_dof", pw.chi2_dof()}, {"points", phis.size()}};
        if (cfg.bootstrap > 0) {
          const auto sd = bootstrap_sd(phis.size(), cfg.bootstrap, cfg.seed, [&](const auto& idx) {
            return fit_phi_j_power(pick(phis, idx), pick(y0s, idx), pick(y0e, idx));
          });
          if (!sd.empty()) j["phi_J_err_bootstrap"] = sd[0], j["exponent_err_bootstrap"] = sd[2];
        }
        out["phi_J"].push_back(j);
      }
      const FitResult qd = fit_phi_j_quadratic(phis, y0s, y0e);
      if (qd.ok) {
        out["phi_J"].push_back({{"alpha", alpha}, {"quantity", quantity}, {"method", "quadratic"},
                                {"phi_J", qd.p[0]}, {"phi_J_err", qd.err[0]}, {"c1", qd.p[1]},
                                {"c2", qd.p[2]}, {"chi2_dof", qd.chi2_dof()}, {"points", phis.size()}});
      }
    }
    // 3. critical scaling for each rate_max, 4. the collapse
    if (in_list(alpha, cfg.scaling_alpha)) {
      nlohmann::json chosen;
      double chosen_d = 1e300;
      for (double rmax : cfg.scaling_rate_max) {
        std::vector<double> phi, rate, p, e;
        for (const auto* s : pts)
          if (s->phi >= cfg.phi_min - 1e-12 && s->phi <= cfg.phi_max + 1e-12 && s->rate <= rmax * (1 + 1e-12) && has(s, "p")) {
            phi.push_back(s->phi);
            rate.push_back(s->rate);
            p.push_back(s->obs.at("p").mean);
            e.push_back(s->obs.at("p").err);
          }
        const FitResult f = fit_scaling(phi, rate, p, e, cfg.order);
        if (!f.ok) {
          out["scaling"].push_back({{"alpha", alpha}, {"rate_max", rmax}, {"status", "failed"},
                                    {"reason", f.reason}, {"points", phi.size()}});
          continue;
        }
        const double b = f.p[1], y = f.p[2], zn = b + y;
        const double vb = f.cov_at(1, 1), vy = f.cov_at(2, 2), cby = f.cov_at(1, 2);
        // q = y / (b + y), 1/znu = 1 / (b + y): first-order propagation with the covariance
        const double dqb = -y / (zn * zn), dqy = b / (zn * zn), dz = -1.0 / (zn * zn);
        const double q_err = std::sqrt(dqb * dqb * vb + dqy * dqy * vy + 2 * dqb * dqy * cby);
        const double z_err = std::sqrt(dz * dz * (vb + vy + 2 * cby));
        nlohmann::json j = {{"alpha", alpha}, {"rate_max", rmax}, {"status", "ok"},
                            {"phi_J", f.p[0]}, {"phi_J_err", f.err[0]}, {"beta", b}, {"beta_err", f.err[1]},
                            {"y", y}, {"y_err", f.err[2]}, {"q", y / zn}, {"q_err", q_err},
                            {"one_over_znu", 1.0 / zn}, {"one_over_znu_err", z_err},
                            {"chi2_dof", f.chi2_dof()}, {"points", phi.size()},
                            {"c", std::vector<double>(f.p.begin() + 3, f.p.end())}};
        if (cfg.bootstrap > 0) {
          const auto sd = bootstrap_sd(phi.size(), cfg.bootstrap, cfg.seed, [&](const auto& idx) {
            return fit_scaling(pick(phi, idx), pick(rate, idx), pick(p, idx), pick(e, idx), cfg.order);
          });
          if (!sd.empty()) j["phi_J_err_bootstrap"] = sd[0], j["beta_err_bootstrap"] = sd[1], j["y_err_bootstrap"] = sd[2];
        }
        out["scaling"].push_back(j);
        const double d = std::abs(std::log(rmax / cfg.collapse_rate_max));
        if (d < chosen_d) chosen_d = d, chosen = j;
      }
      if (!chosen.is_null()) {
        const double pj = chosen["phi_J"], q = chosen["q"], iz = chosen["one_over_znu"];
        nlohmann::json c = {{"alpha", alpha}, {"rate_max", chosen["rate_max"]}, {"phi_J", pj},
                            {"q", q}, {"one_over_znu", iz}, {"points", nlohmann::json::array()}};
        for (const auto* s : pts)
          if (has(s, "p"))
            c["points"].push_back({{"phi", s->phi}, {"rate", s->rate},
                                   {"x", (s->phi - pj) / std::pow(s->rate, iz)},
                                   {"p_scaled", s->obs.at("p").mean / std::pow(s->rate, q)},
                                   {"p_scaled_err", s->obs.at("p").err / std::pow(s->rate, q)}});
        out["collapse"].push_back(c);
      }
    }
    // 5. Z_J: Z without rattlers at the smallest rate, interpolated to phi_J (from p)
    double rmin = 1e300;
    for (const auto* s : pts)
      if (has(s, "Z_no_rattlers")) rmin = std::min(rmin, s->rate);
    // phi_J: the power-law fit of p0, else the quadratic, else the scaling fit of the collapse
    double pj = std::nan(""), pj_err = 0;
    std::string source;
    for (const char* method : {"power", "quadratic"})
      for (const auto& e : out["phi_J"])
        if (std::isnan(pj) && e["alpha"] == alpha && e["quantity"] == "p" && e["method"] == method)
          pj = e["phi_J"], pj_err = e["phi_J_err"], source = std::string("herschel_bulkley_") + method;
    for (const auto& e : out["collapse"])
      if (std::isnan(pj) && e["alpha"] == alpha)
        for (const auto& f : out["scaling"])
          if (f["alpha"] == alpha && f["status"] == "ok" && f["rate_max"] == e["rate_max"])
            pj = f["phi_J"], pj_err = f["phi_J_err"], source = "scaling";
    if (std::isfinite(pj) && rmin < 1e300) {
      std::vector<const StatePoint*> at;
      for (const auto* s : pts)
        if (s->rate == rmin && has(s, "Z_no_rattlers")) at.push_back(s);
      std::sort(at.begin(), at.end(), [](auto* a, auto* b) { return a->phi < b->phi; });
      for (std::size_t k = 0; k + 1 < at.size(); ++k) {
        const StatePoint *a = at[k], *b = at[k + 1];
        if (!(a->phi <= pj && pj <= b->phi)) continue;
        const double t = (pj - a->phi) / (b->phi - a->phi);
        nlohmann::json j = {{"alpha", alpha}, {"rate", rmin}, {"phi_J", pj}, {"phi_J_err", pj_err},
                            {"phi_J_source", source}};
        for (const char* key : {"Z_no_rattlers", "frac_side_side", "frac_tip_side", "frac_tip_tip", "Z_side_once", "rattler_fraction"}) {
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
        break;
      }
    }
  }
  return out;
}

} // namespace shearjam
