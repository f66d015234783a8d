#pragma once
// Steady-state averages of a run (samples with strain > discard) with autocorrelation-aware
// errors, assembled into the summary.json document.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "shearjam/angle_histogram.hpp"
#include "shearjam/config.hpp"
#include "shearjam/observables.hpp"

namespace shearjam {

struct Performance {
  std::int64_t steps = 0;
  double wall_seconds = 0.0;
  std::uint64_t neighbor_builds = 0;
  int threads = 1;
};

// The "observables" block: each entry {mean, err, blocks, converged}. p, sigma, sigma_xy, N1,
// theta_minus_deg, eta, eta_p, mu and J are functions of the averaged total stress tensor
// (errors by jackknife over blocks); theta2_deg is the director of the averaged nematic order.
nlohmann::json steady_state_observables(const std::vector<Sample>& samples, double discard,
                                        double rate);

// The contact_angle block: theta_edges (radians, [0, pi]), u_edges, P, P_err, R, R_err (both
// species), P_small, P_big; r = angles.result(bins).
nlohmann::json contact_angle_block(const AngleHistogram& angles, const AngleBins& bins,
                                   const AngleHistogram::Result& r);

nlohmann::json make_summary(const Config& c, const std::vector<Sample>& samples,
                            double sample_every, const Performance& perf,
                            const AngleHistogram& angles, const AngleBins& bins);

} // namespace shearjam
