#pragma once
// HDF5 output: the sampled time series (one 1-D float64 dataset per observable, all against
// the dataset "strain"). Written atomically, without object timestamps (same samples, same
// bytes).
#include <string>
#include <vector>

#include "shearjam/angle_histogram.hpp"
#include "shearjam/observables.hpp"

namespace shearjam {

// Names of the datasets written by write_timeseries, in order.
const std::vector<std::string>& timeseries_names();

// The per-sample value of every time-series column (same order as timeseries_names()).
std::vector<double> timeseries_row(const Sample& s, double rate);

// With angles and bins, also the group contact_angle/: theta_edges, u_edges (arc coordinate
// edges, fraction of the perimeter), P, P_err, R, R_err, F (F(theta) Lp / F_total), each for
// both species and with suffix _small / _big.
void write_timeseries(const std::string& path, const std::vector<Sample>& samples, double rate,
                      const AngleHistogram* angles = nullptr, const AngleBins* bins = nullptr);

} // namespace shearjam
