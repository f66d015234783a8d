#include "shearjam/analysis/compression.hpp"

#include <cmath>
#include <fmt/format.h>
#include <tuple>

namespace shearjam {

std::string read_jam_summary(const nlohmann::json& j, const std::string& path, JamRecord& r) {
  try {
    r.path = path;
    const auto& sys = j.at("config").at("system");
    r.alpha = sys.at("alpha").get<double>();
    r.N = sys.at("N").get<long long>();
    r.seed = sys.at("seed").get<long long>();
    const auto& b = j.at("jamming");
    r.protocol = b.at("protocol").get<std::string>();
    r.converged = b.at("converged").get<bool>();
    for (const auto& [k, v] : b.items())
      if (v.is_number()) r.values[k] = v.get<double>();
    if (!r.values.count("phi_J")) return "summary.json has no jamming.phi_J";
  } catch (const nlohmann::json::exception& e) {
    return fmt::format("summary.json lacks a key the analysis needs ({})", e.what());
  }
  return {};
}

std::string jamming_csv(const std::vector<JamRecord>& runs) {
  std::string out = "alpha,N,seed,protocol,converged";
  for (const char* q : kJamQuantities) out += std::string(",") + q;
  out += ",path\n";
  for (const auto& r : runs) {
    out += fmt::format("{},{},{},{},{}", r.alpha, r.N, r.seed, r.protocol, r.converged ? 1 : 0);
    for (const char* q : kJamQuantities) {
      const auto it = r.values.find(q);
      out += it == r.values.end() ? "," : fmt::format(",{:.10g}", it->second);
    }
    out += "," + r.path + "\n";
  }
  return out;
}

nlohmann::json compression_summary(const std::vector<JamRecord>& runs) {
  std::map<std::tuple<double, long long, std::string>, std::vector<const JamRecord*>> groups;
  for (const auto& r : runs) groups[{r.alpha, r.N, r.protocol}].push_back(&r);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [key, g] : groups) {
    nlohmann::json e = {{"alpha", std::get<0>(key)}, {"N", std::get<1>(key)},
                        {"protocol", std::get<2>(key)}};
    int bad = 0;
    for (const auto* r : g) bad += !r->converged;
    e["runs"] = static_cast<int>(g.size()) - bad;
    e["not_converged"] = bad;
    for (const char* q : kJamQuantities) {
      double s = 0, s2 = 0;
      int n = 0;
      for (const auto* r : g) {
        const auto it = r->values.find(q);
        if (!r->converged || it == r->values.end()) continue;
        s += it->second;
        s2 += it->second * it->second;
        ++n;
      }
      if (n == 0) {
        e[q] = nullptr;
        continue;
      }
      const double mean = s / n;
      const double sd = n > 1 ? std::sqrt(std::max(0.0, (s2 - n * mean * mean) / (n - 1))) : 0.0;
      e[q] = {{"mean", mean},
              {"err", n > 1 ? nlohmann::json(sd / std::sqrt(n)) : nlohmann::json()},
              {"sd", n > 1 ? nlohmann::json(sd) : nlohmann::json()}};
    }
    out.push_back(e);
  }
  return out;
}

} // namespace shearjam
