#pragma once
// Independent reference computations for the tests: brute-force geometry, Gauss-Legendre
// quadrature over the particle area, an O(N^2) all-images force loop. Deliberately simple and
// slow; they share nothing with the production code except the pair kernel where stated.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/contact.hpp"
#include "shearjam/particles.hpp"

namespace ref {

using shearjam::Vec2;

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n; accurate to round-off).
inline void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), pp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1.0, p2 = 0.0;
      for (int k = 1; k <= n; ++k) {
        const double p3 = p2;
        p2 = p1;
        p1 = ((2.0 * k - 1.0) * z * p2 - (k - 1.0) * p3) / k;
      }
      pp = n * (z * p1 - p2) / (z * z - 1.0);
      const double dz = p1 / pp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * pp * pp);
  }
}

// Calls g(dx, dy, weight) for quadrature points covering a spherocylinder (radius R, half
// length A, orientation theta) centred at the origin: the rectangle by a tensor Gauss rule,
// each cap in polar coordinates about its tip. Integrates polynomials of degree < 2n exactly.
template <class G> void integrate_area(double R, double A, double theta, int n, G&& g) {
  std::vector<double> x, w;
  gauss_legendre(n, x, w);
  const double c = std::cos(theta), s = std::sin(theta);
  auto emit = [&](double bx, double by, double wt) { g(c * bx - s * by, s * bx + c * by, wt); };
  if (A > 0)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) emit(A * x[i], R * x[j], A * R * w[i] * w[j]);
  for (int side : {-1, 1})
    for (int i = 0; i < n; ++i) { // radius s in [0, R]
      const double rr = 0.5 * R * (x[i] + 1.0), wr = 0.5 * R * w[i];
      for (int j = 0; j < n; ++j) { // angle in the outward half plane
        const double ph = 0.5 * M_PI * x[j], wp = 0.5 * M_PI * w[j];
        emit(side * (A + rr * std::cos(ph)), rr * std::sin(ph), rr * wr * wp);
      }
    }
}

// Brute-force spine distance: minimum over a dense grid of points on both spines.
inline double sampled_spine_distance(Vec2 d, Vec2 ui, double ai, Vec2 uj, double aj, int m) {
  double best = INFINITY;
  for (int p = 0; p <= m; ++p) {
    const double s = ai * (2.0 * p / m - 1.0);
    const double px = d.x + s * ui.x, py = d.y + s * ui.y;
    for (int q = 0; q <= m; ++q) {
      const double t = aj * (2.0 * q / m - 1.0);
      best = std::min(best, std::hypot(px - t * uj.x, py - t * uj.y));
    }
  }
  return best;
}

// Elastic state of a whole configuration computed over all pairs and all lattice images
// (n1, n2 in -2..2, choosing the image with the smallest centre distance). O(N^2).
struct AllPairs {
  std::vector<double> fx, fy, tau;
  double virial[4] = {0, 0, 0, 0};
  double energy = 0.0;
  std::map<std::pair<int, int>, shearjam::ContactType> contacts;
  int across_le = 0; // contacts whose image crosses the y boundary
};

inline Vec2 image_separation(const shearjam::Particles& p, const shearjam::Box& box, int i, int j,
                             int* ny_out = nullptr) {
  Vec2 best{0, 0};
  double b2 = INFINITY;
  for (int n2 = -2; n2 <= 2; ++n2)
    for (int n1 = -2; n1 <= 2; ++n1) {
      const double dx = p.x[i] - p.x[j] + n1 * box.Lx + n2 * box.gamma * box.Ly;
      const double dy = p.y[i] - p.y[j] + n2 * box.Ly;
      if (dx * dx + dy * dy < b2) {
        b2 = dx * dx + dy * dy;
        best = {dx, dy};
        if (ny_out) *ny_out = n2;
      }
    }
  return best;
}

inline AllPairs all_pairs(const shearjam::Particles& p, const shearjam::Box& box) {
  const int n = static_cast<int>(p.size());
  AllPairs out;
  out.fx.assign(n, 0.0);
  out.fy.assign(n, 0.0);
  out.tau.assign(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      int ny = 0;
      const Vec2 d = image_separation(p, box, i, j, &ny);
      const Vec2 ui{std::cos(p.theta[i]), std::sin(p.theta[i])};
      const Vec2 uj{std::cos(p.theta[j]), std::sin(p.theta[j])};
      const auto pf = shearjam::pair_force(d, ui, p.a[i], p.R[i], uj, p.a[j], p.R[j]);
      if (!pf.contact) continue;
      out.contacts[{i, j}] = pf.type;
      out.across_le += ny != 0;
      out.fx[i] += pf.fx;
      out.fy[i] += pf.fy;
      out.fx[j] -= pf.fx;
      out.fy[j] -= pf.fy;
      out.tau[i] += pf.tau_i;
      out.tau[j] += pf.tau_j;
      out.virial[0] += d.x * pf.fx;
      out.virial[1] += d.x * pf.fy;
      out.virial[2] += d.y * pf.fx;
      out.virial[3] += d.y * pf.fy;
      out.energy += pf.energy;
    }
  return out;
}

} // namespace ref
