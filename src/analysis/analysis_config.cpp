// analysis.toml: the keys of AnalysisConfig, all optional; unknown keys and bad values are
// refused with a ConfigError naming them.
#include <cmath>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "shearjam/analysis/rheology.hpp"
#include "shearjam/config.hpp"

namespace shearjam {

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
    if (!st || (sec != "herschel_bulkley" && sec != "scaling" && sec != "phi_J" && sec != "Z_J"))
      throw ConfigError(fmt::format(
          "analysis config: unknown section [{}] (allowed: herschel_bulkley, phi_J, scaling, Z_J)",
          sec));
    for (auto&& [kk, kv] : *st) {
      const std::string key = sec + "." + std::string(kk.str());
      if (key == "herschel_bulkley.rate_max")
        c.hb_rate_max = number(kv, key);
      else if (key == "scaling.alpha")
        c.scaling_alpha = numbers(kv, key);
      else if (key == "scaling.phi_min")
        c.phi_min = number(kv, key);
      else if (key == "scaling.phi_max")
        c.phi_max = number(kv, key);
      else if (key == "scaling.rate_max")
        c.scaling_rate_max = numbers(kv, key);
      else if (key == "scaling.order")
        c.order = static_cast<int>(number(kv, key));
      else if (key == "scaling.collapse_rate_max")
        c.collapse_rate_max = number(kv, key);
      else if (key == "phi_J.min_significance")
        c.min_significance = number(kv, key);
      else if (key == "Z_J.alpha")
        c.zj_alpha = numbers(kv, key);
      else if (key == "Z_J.phi_J")
        c.zj_phi = numbers(kv, key);
      else if (key == "Z_J.phi_J_err")
        c.zj_phi_err = numbers(kv, key);
      else
        throw ConfigError(
            fmt::format("analysis config: unknown key {} (allowed: herschel_bulkley.rate_max, "
                        "phi_J.min_significance, Z_J.alpha, Z_J.phi_J, Z_J.phi_J_err, "
                        "scaling.alpha, phi_min, phi_max, rate_max, order, collapse_rate_max)",
                        key));
    }
  }
  if (!(c.hb_rate_max > 0))
    throw ConfigError("analysis config: herschel_bulkley.rate_max must be > 0");
  if (!(c.phi_min < c.phi_max))
    throw ConfigError("analysis config: scaling.phi_min must be < scaling.phi_max");
  if (c.zj_phi.size() != c.zj_alpha.size() ||
      (!c.zj_phi_err.empty() && c.zj_phi_err.size() != c.zj_alpha.size()))
    throw ConfigError("analysis config: Z_J.alpha, Z_J.phi_J (and Z_J.phi_J_err) must be lists of "
                      "the same length");
  for (double v : c.zj_phi)
    if (!(v > 0 && v < 1))
      throw ConfigError("analysis config: Z_J.phi_J values must lie in (0, 1)");
  if (!(c.min_significance >= 0))
    throw ConfigError("analysis config: phi_J.min_significance must be >= 0 (yield stresses below "
                      "that many errors stay out)");
  if (c.order < 0 || c.order > 8)
    throw ConfigError("analysis config: scaling.order must be in 0..8");
  for (double r : c.scaling_rate_max)
    if (!(r > 0)) throw ConfigError("analysis config: scaling.rate_max values must be > 0");
  return c;
}

} // namespace shearjam
