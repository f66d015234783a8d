#pragma once
// Collecting finished runs for the analysis: every summary.json found (recursively) under the
// given directories or glob patterns, one record per run; duplicates of a state point
// (alpha, phi, rate, N) combined with inverse-variance weights.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "shearjam/analysis/compression.hpp"

namespace shearjam {

struct Measured {
  double mean = 0.0, err = 0.0;
};

struct RunRecord {
  std::string path; // run directory
  double alpha = 0, phi = 0, rate = 0;
  double dt = 0.02; // integrator.dt: runs at different dt are combined as one state point
  long long N = 0, seed = 0;
  double strain_averaged = 0; // strain of the samples in the averages (samples x sample_every)
  std::map<std::string, Measured> obs;
  nlohmann::json contact_angle; // null when absent
};

struct StatePoint {
  double alpha = 0, phi = 0, rate = 0;
  long long N = 0;
  int runs = 0;
  double strain_averaged = 0; // summed over the runs
  std::map<std::string, Measured> obs;
  std::vector<std::string> paths;
};

struct Collection {
  std::vector<RunRecord> runs;
  std::vector<JamRecord> jams; // compressions (`shearjam jam`), compression.hpp
  std::vector<std::string> warnings; // one line per skipped directory: path and why
};

// Scans the arguments (directories, searched recursively, or glob patterns). A directory with
// a run's files but no (valid) summary.json is in progress, failed or incomplete: warned about
// and left out; so is a summary.json that is malformed or lacks the keys the analysis needs.
Collection collect_runs(const std::vector<std::string>& args);

// Inverse-variance combination of runs at the same (alpha, phi, rate, N); an observable whose
// errors are missing or zero in some run is combined with equal weights.
std::vector<StatePoint> combine_runs(const std::vector<RunRecord>& runs);

// CSV tables: runs.csv (a row per run) and points.csv (a row per combined state point), with
// columns alpha, phi, rate, N, ..., then <observable>, <observable>_err for every observable.
std::string runs_csv(const std::vector<RunRecord>& runs);
std::string points_csv(const std::vector<StatePoint>& points);

} // namespace shearjam
