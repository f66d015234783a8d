#pragma once
// Every observable a run reports, one row each: its name, the per-sample quantities it is a
// function of, that function, and how it is estimated. The time series (a column per row with
// `series`), the summary's "observables" block (an entry per row with an estimator) and the
// checks that both agree are all driven by this table, so a new observable of the sampled
// quantities is one row here (ARCHITECTURE.md, recipe).
#include <cstddef>
#include <vector>

#include "shearjam/observables.hpp"

namespace shearjam {

struct ObservableRow {
  // How the summary estimates the row over the averaged samples:
  //   None     - not in the summary (a time-series column only);
  //   Mean     - blocked mean (and error) of the per-sample value;
  //   Function - the function of the inputs' means, its error by jackknife over blocks (block
  //              size: the largest blocking plateau of the first `block_inputs` inputs);
  //   Angle    - as Function, for an angle defined modulo `period` degrees: the jackknife
  //              works on its deviation from the full estimate, wrapped to (-period/2, period/2].
  enum class Estimate { None, Mean, Function, Angle };

  const char* name;
  bool series;             // a column of timeseries.h5
  Estimate estimate;
  std::vector<double (*)(const Sample&)> inputs; // per-sample quantities
  double (*value)(const double* in, double rate); // the observable from its inputs' values
  std::size_t block_inputs = 0; // Function/Angle: inputs that set block size (0 = all)
  double period = 0.0;          // Angle: degrees
};

// The table, in time-series column order (rows with series = false anywhere).
const std::vector<ObservableRow>& observable_table();

// A row's value for one sample (rate: the one that normalises rates, Schedule::rate_scale).
double observable_value(const ObservableRow& row, const Sample& s, double rate);

} // namespace shearjam
