#pragma once
// Rheology fits of the paper (Sec. III A): Herschel-Bulkley (Eq. 34-35), phi_J from the yield
// stress, critical scaling (Eq. 31-33) with its collapse, and Z_J at jamming (Fig. 17-18).
// Each fit is weighted by the error bars; each parameter carries its error from the
// covariance matrix (least_squares.hpp).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shearjam/analysis/least_squares.hpp"
#include "shearjam/analysis/runs.hpp"

namespace shearjam {

struct AnalysisConfig {
  double hb_rate_max = 1e-4;             // [herschel_bulkley] rate_max
  double min_significance = 2.0;         // [phi_J] min_significance: y0 >= this many errors to enter phi_J fits
  std::vector<double> scaling_alpha = {4.0}; // [scaling] alpha
  double phi_min = 0.88, phi_max = 0.911;
  std::vector<double> scaling_rate_max = {1e-4, 8e-5, 6e-5, 4e-5, 2e-5, 1e-5};
  int order = 4;                          // polynomial order of ln g(x), 0..8
  double collapse_rate_max = 4e-5;        // [scaling] collapse_rate_max: fit used for the collapse
  // [Z_J] alpha, phi_J, phi_J_err: a known phi_J per alpha (e.g. the paper's) for Z_J, used
  // instead of the fits' (phi_J_source "config") — for a small study that cannot fit phi_J
  std::vector<double> zj_alpha, zj_phi, zj_phi_err;
  int bootstrap = 0;                      // --bootstrap N (0: none)
  unsigned long long seed = 1;            // bootstrap RNG seed
};

// analysis.toml: all keys optional, unknown keys and bad values rejected (ConfigError).
AnalysisConfig parse_analysis_config(const std::string& toml_text, const std::string& source);

// p = y0 + c rate^n at one (alpha, phi) from (rate, value, err) points.
FitResult fit_herschel_bulkley(const std::vector<double>& rate, const std::vector<double>& y,
                               const std::vector<double>& err);
// y0 = c (phi - phi_J)^ybar: parameters {phi_J, c, ybar}.
FitResult fit_phi_j_power(const std::vector<double>& phi, const std::vector<double>& y0,
                          const std::vector<double>& err);
// y0 = c (phi - phi_J), the power law at ybar = 1 (the paper: ybar = 0.98 +- 0.11), for data
// too sparse for three parameters (from 3 packings): parameters {phi_J, c}.
FitResult fit_phi_j_linear(const std::vector<double>& phi, const std::vector<double>& y0,
                           const std::vector<double>& err);
// y0 = c1 (phi - phi_J) + c2 (phi - phi_J)^2: parameters {phi_J, c1, c2}.
FitResult fit_phi_j_quadratic(const std::vector<double>& phi, const std::vector<double>& y0,
                              const std::vector<double>& err);

// p = rate^q exp(sum_k c_k x^k), x = (phi - phi_J) / rate^(1/znu), znu = beta + y, q = y/znu:
// parameters {phi_J, beta, y, c_0 .. c_order}. Many starts; fails (ok = false, reason) when
// the best fit is unphysical (beta <= 0 or y <= 0, phi_J far outside the data) or when another
// fit of statistically equal quality puts phi_J more than 3 errors away (ambiguous minimum).
FitResult fit_scaling(const std::vector<double>& phi, const std::vector<double>& rate,
                      const std::vector<double>& p, const std::vector<double>& err, int order);

// Everything in fits.json, from the combined state points, separately for each (alpha, N):
// every entry carries both. The phi_J fits use only yield stresses at least min_significance
// errors above zero; each phi_J entry lists the phi it used and those it left out, with why.
nlohmann::json analyze_points(const std::vector<StatePoint>& points, const AnalysisConfig& cfg);

} // namespace shearjam
