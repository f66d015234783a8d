#pragma once
// Weighted nonlinear least squares (GSL's trust-region Levenberg-Marquardt, Jacobian by finite
// differences): minimises chi2 = sum_i ((f(params, i) - y_i) / sigma_i)^2 from several starting
// points and keeps the best converged one. Parameter errors are the square roots of the
// diagonal of the covariance (J^T J)^-1 of the weighted residuals, i.e. they take the sigma_i
// as true standard deviations (not rescaled by chi2/dof).
#include <functional>
#include <string>
#include <vector>

namespace shearjam {

struct FitResult {
  bool ok = false;
  std::string reason;           // why not ok
  std::vector<double> p, err;   // parameters and their errors
  std::vector<double> cov;      // covariance, row-major p.size() x p.size()
  double chi2 = 0.0;
  int dof = 0;
  double chi2_dof() const { return dof > 0 ? chi2 / dof : 0.0; }
  double cov_at(std::size_t i, std::size_t j) const { return cov[i * p.size() + j]; }
};

using ModelFn = std::function<double(const std::vector<double>& params, std::size_t i)>;

// n points with values y and errors sigma (> 0). Each start is a full parameter vector.
// Fails (ok = false) with fewer points than parameters + 1, when no start converges to finite
// parameters, or when the covariance is singular.
FitResult weighted_fit(std::size_t n, const std::vector<double>& y,
                       const std::vector<double>& sigma, const ModelFn& f,
                       const std::vector<std::vector<double>>& starts);

} // namespace shearjam
