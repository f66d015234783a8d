#include "shearjam/line_contacts.hpp"

#include <algorithm>
#include <cmath>

#include "shearjam/geometry.hpp"
#include "shearjam/trig.hpp"

namespace shearjam {

namespace {

struct Line {
  std::int32_t i, j;
  double k;      // u_i x F: d tau_i / ds (k_e / 2R_s per 2R_s)
  double lo, hi; // allowed shift of the contact point along spine i from its model position
  double d = 0.0;
};

// The parallel side-side contacts of rec, with the overlap of the two spines along spine i.
std::vector<Line> lines_of(const Particles& p, const std::vector<ContactRecord>& rec, double tol) {
  std::vector<Line> out;
  for (const auto& c : rec) {
    if (c.type != ContactType::SideSide) continue;
    double si, ci, sj, cj;
    sin_cos(p.theta[c.i], si, ci);
    sin_cos(p.theta[c.j], sj, cj);
    if (std::abs(cross2(ci, si, cj, sj)) > tol) continue;
    const double k = cross2(ci, si, c.fx, c.fy);
    // centre of j along spine i (c.dx, c.dy = c_i - c_j), and the overlap of the two spines
    const double pj = -(c.dx * ci + c.dy * si);
    const double lo = std::max(-p.a[c.i], pj - p.a[c.j]), hi = std::min(p.a[c.i], pj + p.a[c.j]);
    if (!(hi >= lo)) continue; // no overlap along the axis (a side touching an end region)
    out.push_back({c.i, c.j, k, std::min(0.0, lo - c.s), std::max(0.0, hi - c.s)});
  }
  return out;
}

} // namespace

LineResidual line_contact_residual(const Particles& p, const ForceField& f,
                                   const std::vector<ContactRecord>& rec, double parallel_tol) {
  LineResidual r;
  std::vector<Line> lines = lines_of(p, rec, parallel_tol);
  r.line_contacts = static_cast<int>(lines.size());
  std::vector<double> tau(f.tau.begin(), f.tau.end());
  // Cyclic coordinate descent on sum tau_i^2 / I_i: each contact's exact bounded minimiser in
  // turn, until no torque changes by more than 1e-16 of the largest contact torque scale.
  double scale = 0.0;
  for (const auto& c : lines) scale = std::max(scale, std::abs(c.k) * (c.hi - c.lo));
  for (int sweep = 0; sweep < 100000 && scale > 0.0; ++sweep) {
    double change = 0.0;
    for (auto& c : lines) {
      if (c.k == 0.0) continue;
      const double wi = 1.0 / p.I[c.i], wj = 1.0 / p.I[c.j];
      const double ti = tau[c.i] - c.d * c.k, tj = tau[c.j] + c.d * c.k; // without this one
      const double d = std::clamp((tj * wj - ti * wi) / (c.k * (wi + wj)), c.lo, c.hi);
      change = std::max(change, std::abs(d - c.d) * std::abs(c.k));
      c.d = d;
      tau[c.i] = ti + d * c.k;
      tau[c.j] = tj - d * c.k;
    }
    if (change <= 1e-16 * scale) break;
  }
  double m2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    m2 = std::max({m2, f.fx[i] * f.fx[i] + f.fy[i] * f.fy[i], tau[i] * tau[i] / p.I[i]});
  r.max_force = std::sqrt(m2);
  return r;
}

} // namespace shearjam
