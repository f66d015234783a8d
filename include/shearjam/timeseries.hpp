#pragma once
// HDF5 output: the sampled time series (one 1-D float64 dataset per observable, all against
// the dataset "strain") and the final configuration. Written atomically.
#include <string>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/observables.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

// Names of the datasets written by write_timeseries, in order.
const std::vector<std::string>& timeseries_names();

// The per-sample value of every time-series column (same order as timeseries_names()).
std::vector<double> timeseries_row(const Sample& s, double rate);

void write_timeseries(const std::string& path, const std::vector<Sample>& samples, double rate);

// Final configuration: datasets x, y, theta (radians, continuous), R, a (spine half-length),
// type (0 small, 1 big); attributes L, gamma (Lees-Edwards offset), strain, alpha, step.
void write_configuration(const std::string& path, const Particles& p, const Box& box,
                         double strain, long long step, double alpha);

} // namespace shearjam
