#include "shearjam/analysis/runs.hpp"

#include "shearjam/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <glob.h>
#include <set>
#include <tuple>

namespace fs = std::filesystem;

namespace shearjam {
namespace {

bool looks_like_run(const fs::path& d) {
  for (const char* f : {"config.toml", "checkpoint.bin", "timeseries.h5", "jam-state.json"})
    if (fs::exists(d / f)) return true;
  return false;
}

// Reads one summary.json; returns an error message, empty on success.
std::string read_summary(const fs::path& dir, RunRecord& r) {
  std::ifstream in(dir / "summary.json");
  if (!in) return "summary.json cannot be read";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return "summary.json is not valid JSON (truncated or corrupt)";
  }
  try {
    r.path = dir.string();
    const auto& sys = j.at("config").at("system");
    r.alpha = sys.at("alpha").get<double>();
    r.phi = sys.at("phi").get<double>();
    if (!sys.at("N").is_number_integer() || sys["N"].get<long long>() < 1 || sys["N"].get<long long>() > 2147483647)
      return fmt::format("summary.json has config.system.N = {} (allowed: an integer 1 to 2147483647)", sys["N"].dump());
    r.N = sys.at("N").get<long long>();
    r.seed = sys.value("seed", 0LL);
    const auto& shear = j.at("config").at("shear");
    if (const auto proto = shear.value("protocol", std::string("steady")); proto != "steady")
      return fmt::format("a run with shear.protocol = {} ({}), not part of the steady-shear "
                         "analysis",
                         shear["protocol"].dump(),
                         proto == "oscillatory" ? "G', G'' are in its summary.json"
                                                : "its observables are in its summary.json");
    r.rate = shear.at("rate").get<double>();
    if (j["config"].contains("integrator")) r.dt = j["config"]["integrator"].value("dt", 0.02);
    if (!(std::isfinite(r.rate) && r.rate > 0))
      return fmt::format("summary.json has config.shear.rate = {} (allowed: > 0)", r.rate);
    if (!(std::isfinite(r.alpha) && r.alpha >= 0))
      return fmt::format("summary.json has config.system.alpha = {} (allowed: >= 0)", r.alpha);
    if (!(r.phi > 0 && r.phi < 1)) return fmt::format("summary.json has config.system.phi = {} (allowed: 0 < phi < 1)", r.phi);
    const auto& st = j.at("strain");
    r.strain_averaged = st.at("samples").get<double>() * st.at("sample_every").get<double>();
    for (const auto& [k, v] : j.at("observables").items()) {
      if (!v.is_object() || !v.contains("mean") || !v["mean"].is_number()) continue;
      Measured m;
      m.mean = v["mean"].get<double>();
      m.err = v.contains("err") && v["err"].is_number() ? v["err"].get<double>() : std::nan("");
      r.obs[k] = m;
    }
    if (!r.obs.count("p")) return "summary.json has no observables.p";
    if (j.contains("contact_angle")) r.contact_angle = j["contact_angle"];
  } catch (const nlohmann::json::exception& e) {
    return fmt::format("summary.json lacks a key the analysis needs ({})", e.what());
  }
  return {};
}

void scan(const fs::path& root, Collection& c, std::set<std::string>& seen) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    c.warnings.push_back(fmt::format("{}: not a directory, skipped", root.string()));
    return;
  }
  std::vector<fs::path> dirs{root};
  for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_directory(ec)) dirs.push_back(it->path());
  std::sort(dirs.begin(), dirs.end());
  for (const auto& d : dirs) {
    const std::string key = fs::weakly_canonical(d, ec).string();
    if (!seen.insert(key).second) continue;
    const bool has_summary = fs::exists(d / "summary.json");
    if (!has_summary) {
      if (looks_like_run(d))
        c.warnings.push_back(fmt::format("{}: no summary.json (run in progress, failed or "
                                         "incomplete), left out", d.string()));
      continue;
    }
    if (std::ifstream jin(d / "summary.json"); jin) { // a compression, not a shear run
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(jin);
      } catch (const nlohmann::json::exception&) {
      }
      if (j.is_object() && j.contains("jamming")) {
        JamRecord jr;
        const std::string err = read_jam_summary(j, d.string(), jr);
        if (!err.empty()) c.warnings.push_back(fmt::format("{}: {}, left out", d.string(), err));
        else c.jams.push_back(std::move(jr));
        continue;
      }
    }
    RunRecord r;
    const std::string err = read_summary(d, r);
    if (!err.empty()) c.warnings.push_back(fmt::format("{}: {}, left out", d.string(), err));
    else c.runs.push_back(std::move(r));
  }
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; }

std::vector<std::string> observable_keys(const std::vector<std::map<std::string, Measured>>& maps) {
  std::set<std::string> k;
  for (const auto& m : maps)
    for (const auto& [name, v] : m) k.insert(name);
  return {k.begin(), k.end()};
}

} // namespace

Collection collect_runs(const std::vector<std::string>& args) {
  Collection c;
  std::set<std::string> seen;
  for (const auto& a : args) {
    if (a.find_first_of("*?[") != std::string::npos) {
      glob_t g{};
      const bool any = ::glob(a.c_str(), 0, nullptr, &g) == 0;
      if (any)
        for (std::size_t i = 0; i < g.gl_pathc; ++i) scan(g.gl_pathv[i], c, seen);
      ::globfree(&g);
      if (!any) throw ConfigError(fmt::format("analyze: {} matches nothing (a typo?); nothing written", a));
    } else {
      std::error_code ec;
      if (!fs::is_directory(a, ec))
        throw ConfigError(fmt::format("analyze: {} is not a directory (a typo?); nothing written", a));
      scan(a, c, seen);
    }
  }
  return c;
}

std::vector<StatePoint> combine_runs(const std::vector<RunRecord>& runs) {
  std::map<std::tuple<double, double, double, long long>, std::vector<const RunRecord*>> groups;
  for (const auto& r : runs) groups[{r.alpha, r.phi, r.rate, r.N}].push_back(&r);
  std::vector<StatePoint> out;
  for (const auto& [key, rs] : groups) {
    StatePoint p;
    std::tie(p.alpha, p.phi, p.rate, p.N) = key;
    p.runs = static_cast<int>(rs.size());
    std::set<std::string> names;
    for (const auto* r : rs) {
      p.paths.push_back(r->path);
      p.strain_averaged += r->strain_averaged;
      for (const auto& [k, v] : r->obs) names.insert(k);
    }
    for (const auto& k : names) {
      std::vector<Measured> ms;
      for (const auto* r : rs)
        if (r->obs.count(k)) ms.push_back(r->obs.at(k));
      bool weights = true;
      for (const auto& m : ms) weights = weights && std::isfinite(m.err) && m.err > 0;
      double sw = 0, swm = 0;
      for (const auto& m : ms) {
        const double w = weights ? 1.0 / (m.err * m.err) : 1.0;
        sw += w;
        swm += w * m.mean;
      }
      Measured c;
      c.mean = swm / sw;
      if (weights) {
        c.err = 1.0 / std::sqrt(sw);
      } else { // equal weights: error of the mean from the errors given, where given
        double s2 = 0;
        for (const auto& m : ms) s2 += std::isfinite(m.err) ? m.err * m.err : 0.0;
        c.err = std::sqrt(s2) / static_cast<double>(ms.size());
      }
      // With three or more runs (seeds) their scatter is a measured error too: the combined
      // error is never below sd / sqrt(n). At alpha = 4, N = 256 the seeds scatter 2-3 times
      // more than each run's blocking error says (long-lived states; studies/alpha4).
      if (ms.size() >= 3) {
        double sd2 = 0;
        for (const auto& m : ms) sd2 += (m.mean - c.mean) * (m.mean - c.mean);
        const double n = static_cast<double>(ms.size());
        c.err = std::max(c.err, std::sqrt(sd2 / (n - 1) / n));
      }
      p.obs[k] = c;
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::string runs_csv(const std::vector<RunRecord>& runs) {
  std::vector<std::map<std::string, Measured>> maps;
  for (const auto& r : runs) maps.push_back(r.obs);
  const auto keys = observable_keys(maps);
  std::string s = "path,alpha,phi,rate,N,seed,strain_averaged";
  for (const auto& k : keys) s += fmt::format(",{},{}_err", k, k);
  s += "\n";
  for (const auto& r : runs) {
    s += fmt::format("\"{}\",{},{},{},{},{},{}", r.path, num(r.alpha), num(r.phi), num(r.rate), r.N,
                     r.seed, num(r.strain_averaged));
    for (const auto& k : keys) {
      const auto it = r.obs.find(k);
      s += it == r.obs.end() ? std::string(",,") : fmt::format(",{},{}", num(it->second.mean), num(it->second.err));
    }
    s += "\n";
  }
  return s;
}

std::string points_csv(const std::vector<StatePoint>& points) {
  std::vector<std::map<std::string, Measured>> maps;
  for (const auto& p : points) maps.push_back(p.obs);
  const auto keys = observable_keys(maps);
  std::string s = "alpha,phi,rate,N,runs,strain_averaged";
  for (const auto& k : keys) s += fmt::format(",{},{}_err", k, k);
  s += "\n";
  for (const auto& p : points) {
    s += fmt::format("{},{},{},{},{},{}", num(p.alpha), num(p.phi), num(p.rate), p.N, p.runs,
                     num(p.strain_averaged));
    for (const auto& k : keys) {
      const auto it = p.obs.find(k);
      s += it == p.obs.end() ? std::string(",,") : fmt::format(",{},{}", num(it->second.mean), num(it->second.err));
    }
    s += "\n";
  }
  return s;
}

} // namespace shearjam
