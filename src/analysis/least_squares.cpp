#include "shearjam/analysis/least_squares.hpp"

#include <cmath>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <limits>
#include <memory>

namespace shearjam {
namespace {

struct Problem {
  const std::vector<double>* y;
  const std::vector<double>* sigma;
  const ModelFn* f;
  std::size_t np;
};

int residuals(const gsl_vector* x, void* data, gsl_vector* r) {
  const auto* pr = static_cast<const Problem*>(data);
  std::vector<double> p(pr->np);
  for (std::size_t k = 0; k < pr->np; ++k) p[k] = gsl_vector_get(x, k);
  for (std::size_t i = 0; i < pr->y->size(); ++i) {
    const double v = ((*pr->f)(p, i) - (*pr->y)[i]) / (*pr->sigma)[i];
    gsl_vector_set(r, i, std::isfinite(v) ? v : 1e30);
  }
  return GSL_SUCCESS;
}

void quiet_gsl(const char*, const char*, int, int) {} // failures are reported through status

} // namespace

FitResult weighted_fit(std::size_t n, const std::vector<double>& y,
                       const std::vector<double>& sigma, const ModelFn& f,
                       const std::vector<std::vector<double>>& starts) {
  FitResult best;
  best.reason = "no starting point";
  if (starts.empty()) return best;
  const std::size_t np = starts.front().size();
  if (n < np + 1) {
    best.reason = "too few points (" + std::to_string(n) + " for " + std::to_string(np) + " parameters)";
    return best;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!(sigma[i] > 0) || !std::isfinite(y[i])) {
      best.reason = "a point has no positive error bar";
      return best;
    }
  gsl_set_error_handler(&quiet_gsl);
  Problem pr{&y, &sigma, &f, np};
  best.chi2 = std::numeric_limits<double>::infinity();
  for (const auto& s : starts) {
    gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
    par.trs = gsl_multifit_nlinear_trs_lmaccel;
    std::unique_ptr<gsl_multifit_nlinear_workspace, decltype(&gsl_multifit_nlinear_free)> w(
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, np), gsl_multifit_nlinear_free);
    gsl_multifit_nlinear_fdf fdf{};
    fdf.f = residuals;
    fdf.df = nullptr; // finite differences
    fdf.n = n;
    fdf.p = np;
    fdf.params = &pr;
    std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> x0(gsl_vector_alloc(np), gsl_vector_free);
    for (std::size_t k = 0; k < np; ++k) gsl_vector_set(x0.get(), k, s[k]);
    if (gsl_multifit_nlinear_init(x0.get(), &fdf, w.get()) != GSL_SUCCESS) continue;
    int info = 0;
    const int status = gsl_multifit_nlinear_driver(500, 1e-10, 1e-10, 1e-12, nullptr, nullptr, &info, w.get());
    if (status != GSL_SUCCESS) continue;
    const gsl_vector* r = gsl_multifit_nlinear_residual(w.get());
    double chi2 = 0;
    gsl_blas_ddot(r, r, &chi2);
    if (!std::isfinite(chi2) || chi2 >= best.chi2) continue;
    const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
    const gsl_matrix* J = gsl_multifit_nlinear_jac(w.get());
    std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> C(gsl_matrix_alloc(np, np), gsl_matrix_free);
    if (gsl_multifit_nlinear_covar(J, 1e-12, C.get()) != GSL_SUCCESS) continue;
    FitResult fr;
    fr.ok = true;
    fr.chi2 = chi2;
    fr.dof = static_cast<int>(n - np);
    for (std::size_t k = 0; k < np; ++k) {
      fr.p.push_back(gsl_vector_get(x, k));
      const double v = gsl_matrix_get(C.get(), k, k);
      fr.err.push_back(v > 0 ? std::sqrt(v) : std::nan(""));
      for (std::size_t l = 0; l < np; ++l) fr.cov.push_back(gsl_matrix_get(C.get(), k, l));
    }
    bool finite = true;
    for (std::size_t k = 0; k < np; ++k) finite = finite && std::isfinite(fr.p[k]) && std::isfinite(fr.err[k]);
    if (!finite) continue; // a singular direction: some parameter is not determined
    best = fr;
  }
  if (!best.ok && best.reason == "no starting point") best.reason = "no start converged to a determined fit";
  return best;
}

} // namespace shearjam
