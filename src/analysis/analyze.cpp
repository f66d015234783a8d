#include "shearjam/analysis/analyze.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <sys/wait.h>

#include "shearjam/analysis/report.hpp"
#include "shearjam/analysis/rheology.hpp"
#include "shearjam/analysis/runs.hpp"
#include "shearjam/atomic_file.hpp"
#include "shearjam/config.hpp"
#include "shearjam/dir_lock.hpp"
#include "shearjam/figures_script.hpp"

namespace fs = std::filesystem;

namespace shearjam {

AnalyzeReport analyze(const AnalyzeOptions& opt) {
  if (opt.inputs.empty()) throw ConfigError("analyze: give at least one run directory or glob");
  if (opt.out.empty()) throw ConfigError("analyze: --out is required");
  if (opt.bootstrap < 0) throw ConfigError(fmt::format("analyze: --bootstrap {} (allowed: >= 0)", opt.bootstrap));
  AnalysisConfig cfg;
  if (!opt.config_path.empty()) {
    std::ifstream in(opt.config_path);
    if (!in) throw ConfigError(fmt::format("analyze: --config {}: cannot be read", opt.config_path));
    std::stringstream ss;
    ss << in.rdbuf();
    cfg = parse_analysis_config(ss.str(), opt.config_path);
  }
  cfg.bootstrap = opt.bootstrap;
  AnalyzeReport rep;
  const Collection col = collect_runs(opt.inputs);
  rep.warnings = col.warnings;
  if (col.runs.empty() && col.jams.empty()) {
    std::string why;
    for (const auto& w : col.warnings) why += "; " + w;
    throw ConfigError(fmt::format("analyze: no finished run (summary.json) under the given directories{}; "
                                  "nothing written", why));
  }
  const auto points = combine_runs(col.runs);
  // The analysis treats the time step as converged: runs at several dt of one (alpha, N) are
  // combined as if equal, which a time-step study must not be.
  std::map<std::pair<double, long long>, std::set<double>> dts;
  for (const auto& r : col.runs) dts[{r.alpha, r.N}].insert(r.dt);
  for (const auto& [k, v] : dts)
    if (v.size() > 1)
      rep.warnings.push_back(fmt::format("alpha = {}, N = {}: runs at {} time steps (integrator.dt = {}) are combined "
                                         "as one; analyse a time-step study separately",
                                         k.first, k.second, v.size(), fmt::join(v, ", ")));
  rep.runs = col.runs.size();
  rep.points = points.size();
  const fs::path out(opt.out);
  fs::create_directories(out);
  const DirLock lock(out, "analyze");
  // The folder is rewritten as a whole: figures of an earlier analysis go first (also with
  // --no-figures), so the directory shows only what these data allow.
  for (const auto& e : fs::directory_iterator(out)) {
    const auto name = e.path().filename().string();
    if (name.starts_with("fig_") && (name.ends_with(".png") || name.ends_with(".pdf"))) fs::remove(e.path());
  }
  write_file_atomic((out / "runs.csv").string(), runs_csv(col.runs));
  write_file_atomic((out / "points.csv").string(), points_csv(points));
  nlohmann::json fits = analyze_points(points, cfg);
  fits["compression"] = compression_summary(col.jams);
  if (!col.jams.empty())
    write_file_atomic((out / "jamming.csv").string(), jamming_csv(col.jams));
  else
    fs::remove(out / "jamming.csv");
  fits["config"] = {{"herschel_bulkley", {{"rate_max", cfg.hb_rate_max}}},
                    {"scaling", {{"alpha", cfg.scaling_alpha}, {"phi_min", cfg.phi_min},
                                 {"phi_max", cfg.phi_max}, {"rate_max", cfg.scaling_rate_max},
                                 {"order", cfg.order}, {"collapse_rate_max", cfg.collapse_rate_max}}},
                    {"phi_J", {{"min_significance", cfg.min_significance}}},
                    {"Z_J", {{"alpha", cfg.zj_alpha}, {"phi_J", cfg.zj_phi}, {"phi_J_err", cfg.zj_phi_err}}},
                    {"bootstrap", cfg.bootstrap}};
  write_file_atomic((out / "fits.json").string(), fits.dump(2) + "\n");
  rep.fits = fits;
  auto report = [&] {
    write_file_atomic((out / "report.md").string(), report_markdown(opt.inputs, rep.runs, points, fits, rep.figures));
  };
  if (!opt.figures) {
    report();
    return rep;
  }
  const fs::path script = out / ".figures.py";
  write_file_atomic(script.string(), kFiguresScript);
  const std::string cmd = fmt::format("'{}' '{}' '{}'", opt.python, script.string(), out.string());
  const int rc = std::system(cmd.c_str());
  fs::remove(script);
  if (rc != 0)
    throw std::runtime_error(fmt::format("analyze: the figure script failed (exit {}); fits.json and "
                                         "the tables are written. Needs {} with python3-matplotlib",
                                         WIFEXITED(rc) ? WEXITSTATUS(rc) : rc, opt.python));
  for (const auto& e : fs::directory_iterator(out)) {
    const auto name = e.path().filename().string();
    if (name.starts_with("fig_") && name.ends_with(".png")) rep.figures.push_back(name);
  }
  std::sort(rep.figures.begin(), rep.figures.end());
  report();
  return rep;
}

} // namespace shearjam
