// The fit functions of rheology.hpp: Herschel-Bulkley, phi_J from the yield stresses and the
// critical-scaling form, each started from exact solutions of linear sub-problems.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <gsl/gsl_multifit.h>
#include <memory>

#include "shearjam/analysis/rheology.hpp"

namespace shearjam {
namespace {

// Weighted linear least squares: coefficients b minimising sum w_i (y_i - sum_k A_ik b_k)^2.
std::vector<double> linear_fit(const std::vector<std::vector<double>>& A,
                               const std::vector<double>& y, const std::vector<double>& w) {
  const std::size_t n = y.size(), m = A.empty() ? 0 : A.front().size();
  if (n < m || m == 0) return {};
  std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> X(gsl_matrix_alloc(n, m),
                                                            gsl_matrix_free);
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> Y(gsl_vector_alloc(n), gsl_vector_free),
      W(gsl_vector_alloc(n), gsl_vector_free), B(gsl_vector_alloc(m), gsl_vector_free);
  std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> C(gsl_matrix_alloc(m, m),
                                                            gsl_matrix_free);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < m; ++k) gsl_matrix_set(X.get(), i, k, A[i][k]);
    gsl_vector_set(Y.get(), i, y[i]);
    gsl_vector_set(W.get(), i, w[i]);
  }
  std::unique_ptr<gsl_multifit_linear_workspace, decltype(&gsl_multifit_linear_free)> ws(
      gsl_multifit_linear_alloc(n, m), gsl_multifit_linear_free);
  double chi2 = 0;
  if (gsl_multifit_wlinear(X.get(), W.get(), Y.get(), B.get(), C.get(), &chi2, ws.get()) != 0)
    return {};
  std::vector<double> b(m);
  for (std::size_t k = 0; k < m; ++k) b[k] = gsl_vector_get(B.get(), k);
  return b;
}

std::vector<double> inv_var(const std::vector<double>& err) {
  std::vector<double> w(err.size());
  for (std::size_t i = 0; i < err.size(); ++i) w[i] = 1.0 / (err[i] * err[i]);
  return w;
}

} // namespace

FitResult fit_herschel_bulkley(const std::vector<double>& rate, const std::vector<double>& y,
                               const std::vector<double>& err) {
  const auto w = inv_var(err);
  std::vector<std::vector<double>> starts;
  for (double n = 0.1; n < 1.25; n += 0.1) {
    std::vector<std::vector<double>> A;
    for (double r : rate) A.push_back({1.0, std::pow(r, n)});
    const auto b = linear_fit(A, y, w);
    if (b.size() == 2) starts.push_back({b[0], b[1], n});
  }
  return weighted_fit(
      rate.size(), y, err,
      [&](const std::vector<double>& q, std::size_t i) {
        return q[0] + q[1] * std::pow(rate[i], q[2]);
      },
      starts);
}

namespace {
std::vector<double> phi_j_candidates(const std::vector<double>& phi) {
  const double lo = *std::min_element(phi.begin(), phi.end());
  std::vector<double> c;
  for (double d : {0.0005, 0.002, 0.005, 0.01, 0.02, 0.04}) c.push_back(lo - d);
  return c;
}

// Starts {phi_J, c_1 .. c_k} of a model linear in its coefficients at fixed phi_J: for each
// candidate phi_J, the weighted linear fit of y0 on the k columns row(phi - phi_J).
template <class Row>
std::vector<std::vector<double>> linear_starts(const std::vector<double>& phi,
                                               const std::vector<double>& y0,
                                               const std::vector<double>& w, std::size_t k,
                                               Row row) {
  std::vector<std::vector<double>> starts;
  for (double pj : phi_j_candidates(phi)) {
    std::vector<std::vector<double>> A;
    for (double f : phi) A.push_back(row(f - pj));
    std::vector<double> b = linear_fit(A, y0, w);
    if (b.size() != k) continue;
    b.insert(b.begin(), pj);
    starts.push_back(std::move(b));
  }
  return starts;
}
} // namespace

FitResult fit_phi_j_power(const std::vector<double>& phi, const std::vector<double>& y0,
                          const std::vector<double>& err) {
  if (phi.empty()) return {};
  const auto w = inv_var(err);
  std::vector<std::vector<double>> starts;
  for (double pj : phi_j_candidates(phi))
    for (double yb : {0.7, 1.0, 1.4}) {
      std::vector<std::vector<double>> A;
      for (double f : phi) A.push_back({std::pow(f - pj, yb)});
      const auto b = linear_fit(A, y0, w);
      if (b.size() == 1) starts.push_back({pj, b[0], yb});
    }
  return weighted_fit(
      phi.size(), y0, err,
      [&](const std::vector<double>& q, std::size_t i) {
        const double d = phi[i] - q[0];
        return d > 0 ? q[1] * std::pow(d, q[2]) : std::nan("");
      },
      starts);
}

FitResult fit_phi_j_linear(const std::vector<double>& phi, const std::vector<double>& y0,
                           const std::vector<double>& err) {
  if (phi.empty()) return {};
  const auto starts = linear_starts(phi, y0, inv_var(err), 1,
                                    [](double d) { return std::vector<double>{d}; });
  return weighted_fit(
      phi.size(), y0, err,
      [&](const std::vector<double>& q, std::size_t i) { return q[1] * (phi[i] - q[0]); }, starts);
}

FitResult fit_phi_j_quadratic(const std::vector<double>& phi, const std::vector<double>& y0,
                              const std::vector<double>& err) {
  if (phi.empty()) return {};
  const auto starts = linear_starts(phi, y0, inv_var(err), 2,
                                    [](double d) { return std::vector<double>{d, d * d}; });
  const ModelFn model = [&](const std::vector<double>& q, std::size_t i) {
    const double d = phi[i] - q[0];
    return q[1] * d + q[2] * d * d;
  };
  FitResult f = weighted_fit(phi.size(), y0, err, model, starts);
  if (!f.ok || f.p[2] == 0.0) return f;
  // The fitted parabola has two roots with the same chi2; phi_J is the one just below the
  // data (the largest root not above the smallest phi). Refit from it for its errors.
  const double lo = *std::min_element(phi.begin(), phi.end());
  const double other = f.p[0] - f.p[1] / f.p[2];
  const bool use_other = other <= lo + 1e-12 && (f.p[0] > lo + 1e-12 || other > f.p[0]);
  if (!use_other) return f;
  const double c1 = f.p[1] + 2.0 * f.p[2] * (other - f.p[0]);
  FitResult g = weighted_fit(phi.size(), y0, err, model, {{other, c1, f.p[2]}});
  return g.ok ? g : f;
}

FitResult fit_scaling(const std::vector<double>& phi, const std::vector<double>& rate,
                      const std::vector<double>& p, const std::vector<double>& err, int order) {
  const std::size_t n = phi.size(), nc = static_cast<std::size_t>(order) + 1;
  FitResult fail;
  if (n < nc + 6) { // at least 3 degrees of freedom
    fail.reason =
        fmt::format("too few points ({} for {} parameters; at least {} needed)", n, nc + 3, nc + 6);
    return fail;
  }
  // A collapse of two rates tests nothing (seen on alpha4 data: rates 2e-4 and 1e-4 gave
  // phi_J = 0.879, beta = 0.8 at chi2/dof 9): at least three rates.
  std::vector<double> rates(rate);
  std::sort(rates.begin(), rates.end());
  rates.erase(std::unique(rates.begin(), rates.end()), rates.end());
  if (rates.size() < 3) {
    fail.reason = fmt::format("the points span {} rate(s); a scaling collapse needs at least 3", rates.size());
    return fail;
  }
  auto model = [&](const std::vector<double>& q, std::size_t i) {
    const double znu = q[1] + q[2];
    if (!(znu > 0)) return std::nan("");
    const double x = (phi[i] - q[0]) / std::pow(rate[i], 1.0 / znu);
    double lg = 0, xk = 1;
    for (std::size_t k = 0; k < nc; ++k, xk *= x) lg += q[3 + k] * xk;
    return std::pow(rate[i], q[2] / znu) * std::exp(lg);
  };
  const double lo = *std::min_element(phi.begin(), phi.end()),
               hi = *std::max_element(phi.begin(), phi.end());
  std::vector<FitResult> fits;
  for (int a = 0; a < 5; ++a) {
    const double pj = lo + (hi - lo) * (0.1 + 0.2 * a);
    for (double beta : {2.0, 3.0, 4.0})
      for (double y : {0.6, 1.0, 1.4}) {
        // ln g from a weighted linear fit of ln p - q ln rate in powers of x
        const double znu = beta + y, q = y / znu;
        std::vector<std::vector<double>> A;
        std::vector<double> ly, w;
        for (std::size_t i = 0; i < n; ++i) {
          const double x = (phi[i] - pj) / std::pow(rate[i], 1.0 / znu);
          std::vector<double> row;
          double xk = 1;
          for (std::size_t k = 0; k < nc; ++k, xk *= x) row.push_back(xk);
          A.push_back(row);
          ly.push_back(std::log(p[i]) - q * std::log(rate[i]));
          w.push_back(p[i] * p[i] / (err[i] * err[i]));
        }
        const auto c = linear_fit(A, ly, w);
        if (c.size() != nc) continue;
        std::vector<double> s = {pj, beta, y};
        s.insert(s.end(), c.begin(), c.end());
        FitResult f = weighted_fit(n, p, err, model, {s});
        if (f.ok) fits.push_back(f);
      }
  }
  if (fits.empty()) {
    fail.reason = "no start converged to a determined fit";
    return fail;
  }
  std::sort(fits.begin(), fits.end(),
            [](const FitResult& a, const FitResult& b) { return a.chi2 < b.chi2; });
  const FitResult& best = fits.front();
  if (!(best.p[1] > 0) || !(best.p[2] > 0)) {
    fail.reason =
        fmt::format("unphysical best fit (beta = {:.3g}, y = {:.3g})", best.p[1], best.p[2]);
    return fail;
  }
  if (best.p[0] < lo - 0.05 || best.p[0] > hi + 0.05) {
    fail.reason = fmt::format("phi_J = {:.4f} far outside the data [{}, {}]", best.p[0], lo, hi);
    return fail;
  }
  if (best.err[0] > hi - lo || best.err[1] > best.p[1] || best.err[2] > best.p[2]) {
    fail.reason =
        fmt::format("parameters not determined by the data (phi_J = {:.4f} +- {:.2g}, beta = "
                    "{:.3g} +- {:.2g}, y = {:.3g} +- {:.2g})",
                    best.p[0], best.err[0], best.p[1], best.err[1], best.p[2], best.err[2]);
    return fail;
  }
  for (const auto& f : fits)
    if (f.chi2 <= best.chi2 + 1.0 && std::abs(f.p[0] - best.p[0]) > 3.0 * best.err[0]) {
      fail.reason = fmt::format("ambiguous: fits of equal chi2 give phi_J = {:.5f} and {:.5f}",
                                best.p[0], f.p[0]);
      return fail;
    }
  return best;
}

} // namespace shearjam
