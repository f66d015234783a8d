#include "shearjam/analysis/report.hpp"

#include <cmath>
#include <fmt/format.h>
#include <set>
#include <sstream>

namespace shearjam {
namespace {

// "0.9061 ± 0.0012" with the value to the error's second significant digit.
std::string pm(const nlohmann::json& e, const std::string& key) {
  if (!e.contains(key) || !e[key].is_number()) return "—";
  const double v = e[key].get<double>();
  const std::string ek = key + "_err";
  if (!e.contains(ek) || !e[ek].is_number()) return fmt::format("{:.4g}", v);
  const double err = e[ek].get<double>();
  if (!(err > 0) || !std::isfinite(err)) return fmt::format("{:.4g}", v);
  const int digits = std::max(0, 1 - static_cast<int>(std::floor(std::log10(err))));
  if (digits > 8 || std::abs(v) < 1e-3 || std::abs(v) >= 1e5)
    return fmt::format("{:.3e} ± {:.2e}", v, err);
  return fmt::format("{:.{}f} ± {:.{}f}", v, digits, err, digits);
}

std::string g(const nlohmann::json& e, const std::string& key) {
  return e.contains(key) && e[key].is_number() ? fmt::format("{:.4g}", e[key].get<double>()) : "—";
}

std::string list_phi(const nlohmann::json& a) {
  std::string s;
  for (const auto& v : a) s += (s.empty() ? "" : ", ") + fmt::format("{:.4g}", v.get<double>());
  return s.empty() ? "none" : s;
}

void phi_j_section(std::ostringstream& o, const nlohmann::json& fits) {
  o << "## φ_J from the yield stresses\n\n"
       "Herschel–Bulkley yield stresses y₀(φ) fitted by `power` y₀ = c(φ − φ_J)^ȳ, `quadratic` "
       "y₀ = c₁(φ − φ_J) + c₂(φ − φ_J)² or `linear` y₀ = c(φ − φ_J) (ȳ = 1; from 3 packings on). "
       "Only yield stresses significantly above zero enter.\n\n"
       "| α | N | from | method | φ_J | exponent ȳ | χ²/dof | φ used "
       "|\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : fits["phi_J"]) {
    const bool ok = e.value("status", "ok") == "ok";
    o << fmt::format("| {} | {} | {}₀ | {} | {} | {} | {} | {} |\n", g(e, "alpha"),
                     e.value("N", 0LL), e["quantity"].get<std::string>() == "p" ? "p" : "σ",
                     e["method"].get<std::string>(),
                     ok ? pm(e, "phi_J") : "failed: " + e.value("reason", std::string()),
                     ok ? pm(e, "exponent") : "—", ok ? g(e, "chi2_dof") : "—",
                     list_phi(e.value("used", nlohmann::json::array())));
  }
  std::set<std::string> seen;
  o << "\nLeft out of the φ_J fits:\n\n";
  for (const auto& e : fits["phi_J"]) {
    if (e["method"] != "power") continue;
    for (const auto& x : e.value("excluded", nlohmann::json::array())) {
      const std::string line =
          fmt::format("- α = {}, N = {}, {}₀ at φ = {:.4g}: {}", g(e, "alpha"), e.value("N", 0LL),
                      e["quantity"].get<std::string>() == "p" ? "p" : "σ", x["phi"].get<double>(),
                      x["reason"].get<std::string>());
      if (seen.insert(line).second) o << line << "\n";
    }
  }
  if (seen.empty()) o << "- none\n";
  o << "\n";
}

void hb_section(std::ostringstream& o, const nlohmann::json& fits) {
  o << "## Herschel–Bulkley fits (y = y₀ + c γ̇ⁿ)\n\n| α | N | φ | quantity | y₀ | n | c | χ²/dof | "
       "rates |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (const char* key : {"herschel_bulkley", "herschel_bulkley_rejected"})
    for (const auto& e : fits[key])
      o << fmt::format("| {} | {} | {} | {}{} | {} | {} | {} | {} | {} |\n", g(e, "alpha"),
                       e.value("N", 0LL), g(e, "phi"), e["quantity"].get<std::string>(),
                       std::string(key) == "herschel_bulkley"
                           ? std::string()
                           : " (rejected: " + e.value("reason", std::string("y₀ < 0")) + ")",
                       pm(e, "y0"), pm(e, "n"), pm(e, "c"), g(e, "chi2_dof"), e.value("points", 0));
  o << "\n";
}

void scaling_section(std::ostringstream& o, const nlohmann::json& fits) {
  if (fits["scaling"].empty()) return;
  o << "## Critical scaling (Eq. 31)\n\n| α | N | γ̇_max | φ_J | β | y | q | 1/zν | χ²/dof | points "
       "|\n"
       "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : fits["scaling"]) {
    if (e["status"] != "ok") {
      o << fmt::format("| {} | {} | {} | failed: {} | | | | | | {} |\n", g(e, "alpha"),
                       e.value("N", 0LL), g(e, "rate_max"), e.value("reason", std::string()),
                       e.value("points", 0));
      continue;
    }
    o << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", g(e, "alpha"),
                     e.value("N", 0LL), g(e, "rate_max"), pm(e, "phi_J"), pm(e, "beta"), pm(e, "y"),
                     pm(e, "q"), pm(e, "one_over_znu"), g(e, "chi2_dof"), e.value("points", 0));
  }
  o << "\n";
}

void z_j_section(std::ostringstream& o, const nlohmann::json& fits) {
  if (fits["Z_J"].empty()) return;
  o << "## Z_J and contact types at φ_J\n\n| α | N | γ̇ | φ_J (source) | Z_J | Z_J side–side once | "
       "side–side | tip–side "
       "| tip–tip | rattlers |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : fits["Z_J"])
    o << fmt::format("| {} | {} | {} | {} ({}) | {} | {} | {} | {} | {} | {} |\n", g(e, "alpha"),
                     e.value("N", 0LL), g(e, "rate"), pm(e, "phi_J"),
                     e.value("phi_J_source", std::string()), pm(e, "Z_J"), pm(e, "Z_side_once"),
                     pm(e, "frac_side_side"), pm(e, "frac_tip_side"), pm(e, "frac_tip_tip"),
                     pm(e, "rattler_fraction"));
  o << "\n";
}

void compression_section(std::ostringstream& o, const nlohmann::json& fits) {
  if (!fits.contains("compression") || fits["compression"].empty()) return;
  o << "## Compression-driven jamming (`shearjam jam`)\n\nMean over seeds, error sd/√n "
       "(`jamming.csv` has every run).\n\n| α | N | protocol | runs | φ_J | Z_J | Z_J side–side "
       "once | side–side | tip–side | tip–tip | rattlers | S₂ |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto q = [](const nlohmann::json& e, const char* k) {
    if (!e.contains(k) || e[k].is_null()) return std::string("—");
    return pm(nlohmann::json{{"v", e[k]["mean"]}, {"v_err", e[k]["err"]}}, "v");
  };
  for (const auto& e : fits["compression"]) {
    const int bad = e.value("not_converged", 0);
    o << fmt::format("| {} | {} | {} | {}{} | {} | {} | {} | {} | {} | {} | {} | {} |\n", g(e, "alpha"),
                     e.value("N", 0LL), e.value("protocol", std::string()), e.value("runs", 0),
                     bad ? fmt::format(" (+{} not jammed)", bad) : "", q(e, "phi_J"), q(e, "Z_J"),
                     q(e, "Z_J_side_once"), q(e, "frac_side_side"), q(e, "frac_tip_side"),
                     q(e, "frac_tip_tip"), q(e, "rattler_fraction"), q(e, "S2"));
  }
  o << "\n";
}

void points_section(std::ostringstream& o, const std::vector<StatePoint>& points) {
  o << "## State points\n\nDuplicates (seeds) combined with inverse-variance weights; strain = "
       "strain averaged, "
       "summed over the runs.\n\n| α | N | φ | γ̇ | runs | strain | p | σ | μ | θ₋ (deg) | S₂ | Z | "
       "Z (no rattlers) |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto m = [](const StatePoint& p, const char* k) {
    const auto it = p.obs.find(k);
    if (it == p.obs.end()) return std::string("—");
    return pm(nlohmann::json{{"v", it->second.mean}, {"v_err", it->second.err}}, "v");
  };
  for (const auto& p : points)
    o << fmt::format(
        "| {:g} | {} | {:.4f} | {:g} | {} | {:.3g} | {} | {} | {} | {} | {} | {} | {} |\n", p.alpha,
        p.N, p.phi, p.rate, p.runs, p.strain_averaged, m(p, "p"), m(p, "sigma"), m(p, "mu"),
        m(p, "theta_minus_deg"), m(p, "S2"), m(p, "Z"), m(p, "Z_no_rattlers"));
  o << "\n";
}

} // namespace

std::string report_markdown(const std::vector<std::string>& inputs, std::size_t runs,
                            const std::vector<StatePoint>& points, const nlohmann::json& fits,
                            const std::vector<std::string>& figures) {
  std::ostringstream o;
  std::string in;
  for (const auto& s : inputs) in += (in.empty() ? "`" : ", `") + s + "`";
  o << "# Analysis report\n\nWritten by `shearjam analyze` from " << in << ": " << runs << " runs, "
    << points.size()
    << " state points. Tables: `runs.csv`, `points.csv`; every number below is also in "
       "`fits.json`. "
       "Errors are one standard deviation (fit errors from the covariance, not rescaled by "
       "χ²/dof).\n\n";
  phi_j_section(o, fits);
  hb_section(o, fits);
  scaling_section(o, fits);
  z_j_section(o, fits);
  compression_section(o, fits);
  points_section(o, points);
  if (!figures.empty()) {
    o << "## Figures\n\n";
    for (const auto& f : figures) o << "### " << f << "\n\n![" << f << "](" << f << ")\n\n";
  }
  return o.str();
}

} // namespace shearjam
