#pragma once
// `shearjam analyze RUN_DIR_OR_GLOB... --out OUT [--config analysis.toml] [--bootstrap N]`:
// runs.csv, points.csv, fits.json, report.md and the figures (fig_*.png and .pdf, drawn by the embedded
// scripts/figures.py with Debian's python3-matplotlib).
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shearjam {

struct AnalyzeOptions {
  std::vector<std::string> inputs;
  std::string out;
  std::string config_path; // empty: defaults
  int bootstrap = 0;
  bool figures = true;
  std::string python = "/usr/bin/python3";
};

struct AnalyzeReport {
  std::size_t runs = 0, points = 0;
  std::vector<std::string> warnings, figures;
  nlohmann::json fits; // as written to fits.json
};

// Throws ConfigError for bad options or analysis config, std::runtime_error for I/O or a
// failing figure script.
AnalyzeReport analyze(const AnalyzeOptions& opt);

} // namespace shearjam
