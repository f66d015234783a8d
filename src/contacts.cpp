#include "shearjam/contacts.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shearjam/trig.hpp"

namespace shearjam {

namespace {
constexpr double kPi = std::numbers::pi;

// Gauss-Legendre nodes and weights on [-1, 1] (8 points): averages of cos(m theta) over a
// side-side stretch, where theta(x) = atan2(R, x) is smooth.
constexpr double kGLx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                            -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                            0.7966664774136267,  0.9602898564975363};
constexpr double kGLw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                            0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                            0.2223810344533745, 0.1012285362903763};
} // namespace

AngleBins::AngleBins(double alpha, int cap_bins, int flat_bins, int disk_bins) : alpha_(alpha) {
  // In units of R: quarter cap pi/2, flat side 2 alpha, perimeter 2 pi + 4 alpha.
  const double per = 2.0 * kPi + 4.0 * alpha;
  if (alpha == 0.0) {
    for (int k = 0; k <= disk_bins; ++k) u_edges_.push_back(0.5 * k / disk_bins);
    return;
  }
  const double cap = 0.5 * kPi / per, flat = 2.0 * alpha / per;
  for (int k = 0; k <= cap_bins; ++k) u_edges_.push_back(cap * k / cap_bins);
  for (int k = 1; k <= flat_bins; ++k) u_edges_.push_back(cap + flat * k / flat_bins);
  for (int k = 1; k <= cap_bins; ++k) u_edges_.push_back(cap + flat + cap * k / cap_bins);
  u_edges_.back() = 0.5;
}

std::vector<double> AngleBins::theta_edges() const {
  const double per = 2.0 * kPi + 4.0 * alpha_, a = alpha_; // R = 1
  std::vector<double> th;
  for (double u : u_edges_) {
    const double l = u * per;
    double X, Y;
    if (l <= 0.5 * kPi) { // right cap, psi from 0
      X = a + std::cos(l);
      Y = std::sin(l);
    } else if (l <= 0.5 * kPi + 2.0 * a) {
      X = a - (l - 0.5 * kPi);
      Y = 1.0;
    } else {
      const double psi = 0.5 * kPi + (l - 0.5 * kPi - 2.0 * a);
      X = -a + std::cos(psi);
      Y = std::sin(psi);
    }
    th.push_back(std::atan2(Y, X));
  }
  th.front() = 0.0;
  th.back() = kPi;
  return th;
}

std::size_t AngleBins::bin_of(double u) const {
  const auto it = std::upper_bound(u_edges_.begin(), u_edges_.end(), u);
  const std::ptrdiff_t k = (it - u_edges_.begin()) - 1;
  return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(k, 0, static_cast<std::ptrdiff_t>(size()) - 1));
}

void AngleBins::spread(double u_lo, double u_hi, double w, double* hist) const {
  const std::size_t b0 = bin_of(u_lo), b1 = bin_of(u_hi);
  if (b0 == b1 || !(u_hi > u_lo)) {
    hist[b0] += w;
    return;
  }
  const double inv = w / (u_hi - u_lo);
  for (std::size_t b = b0; b <= b1; ++b) {
    const double lo = std::max(u_lo, u_edges_[b]), hi = std::min(u_hi, u_edges_[b + 1]);
    if (hi > lo) hist[b] += (hi - lo) * inv;
  }
}

double AngleBins::arc_of(double X, double Y, double a, double R) {
  const double per = 2.0 * kPi * R + 4.0 * a;
  double l;
  if (X > a) l = R * std::atan2(Y, X - a);                                  // right cap
  else if (X < -a) l = 0.5 * kPi * R + 2.0 * a + R * (std::atan2(Y, X + a) - 0.5 * kPi); // left
  else l = 0.5 * kPi * R + (a - X);                                          // flat side
  return std::clamp(l / per, 0.0, 0.5);
}

void contact_ends(const Particles& p, const ContactRecord& c, ContactEnd out[2]) {
  const std::int32_t id[2] = {c.i, c.j};
  double ux[2], uy[2];
  for (int e = 0; e < 2; ++e) {
    sin_cos(p.theta[id[e]], uy[e], ux[e]);
  }
  // From the closest point on spine i to that on spine j; c_j - c_i = -(dx, dy).
  const double nx = -c.dx + c.t * ux[1] - c.s * ux[0], ny = -c.dy + c.t * uy[1] - c.s * uy[0];
  const double r = std::hypot(nx, ny);
  const double spine[2] = {c.s, c.t}, sign[2] = {1.0, -1.0};
  for (int e = 0; e < 2; ++e) {
    ContactEnd& end = out[e];
    const std::int32_t k = id[e];
    const double a = p.a[k], R = p.R[k];
    const double mx = sign[e] * nx, my = sign[e] * ny; // towards the other particle
    const double along = r > 0 ? (mx * ux[e] + my * uy[e]) / r : 0.0;
    const double perp = r > 0 ? (-mx * uy[e] + my * ux[e]) / r : 1.0;
    const bool flat = c.type == ContactType::SideSide || std::abs(spine[e]) < a;
    end.k = k;
    end.face = flat ? (perp >= 0 ? 1 : -1) : 0;
    double X = spine[e] + R * along, Y = R * perp;
    if (flat) { // exactly on the flat side: the closest point is interior, the normal perpendicular
      X = spine[e];
      Y = end.face * R;
    }
    const bool fold = Y < 0 || (Y == 0 && X < 0);
    if (fold) {
      X = -X;
      Y = -Y;
    }
    end.X = X;
    end.Y = Y;
    end.folded = fold;
    end.x_lo = end.x_hi = X;
    if (c.type == ContactType::SideSide) {
      // The stretch of this flat side facing the other spine: its ends projected on this axis.
      const int o = 1 - e;
      const double cx = -sign[e] * c.dx, cy = -sign[e] * c.dy; // centre of the other, relative
      const double pc = cx * ux[e] + cy * uy[e];
      const double half = p.a[id[o]] * std::abs(ux[o] * ux[e] + uy[o] * uy[e]);
      double lo = std::max(-a, pc - half), hi = std::min(a, pc + half);
      if (!(hi >= lo)) lo = hi = spine[e];
      if (fold) std::swap(lo, hi), lo = -lo, hi = -hi;
      end.x_lo = lo;
      end.x_hi = hi;
    }
    // u decreases with x along the flat side
    end.u_lo = AngleBins::arc_of(end.x_hi, Y, a, R);
    end.u_hi = AngleBins::arc_of(end.x_lo, Y, a, R);
    if (end.u_lo > end.u_hi) std::swap(end.u_lo, end.u_hi);
  }
}

std::vector<std::uint8_t> find_rattlers(std::size_t n, const std::vector<ContactRecord>& c,
                                        const std::vector<ContactEnd>& ends) {
  std::vector<std::uint8_t> rattler(n, 0);
  std::vector<int> count(n), pos(n), neg(n);
  for (bool changed = true; changed;) {
    std::fill(count.begin(), count.end(), 0);
    std::fill(pos.begin(), pos.end(), 0);
    std::fill(neg.begin(), neg.end(), 0);
    for (std::size_t q = 0; q < c.size(); ++q) {
      if (rattler[c[q].i] || rattler[c[q].j]) continue;
      for (int e = 0; e < 2; ++e) {
        const ContactEnd& end = ends[2 * q + e];
        ++count[end.k];
        pos[end.k] += end.face > 0;
        neg[end.k] += end.face < 0;
      }
    }
    changed = false;
    for (std::size_t k = 0; k < n; ++k)
      if (!rattler[k] && count[k] < 3 && !(pos[k] > 0 && neg[k] > 0)) {
        rattler[k] = 1;
        changed = true;
      }
  }
  return rattler;
}

void measure_contacts(const Particles& p, const std::vector<ContactRecord>& c,
                      const AngleBins& bins, Sample& out, std::vector<double>& hist) {
  const std::size_t n = p.size(), nb = bins.size();
  std::vector<ContactEnd> ends(2 * c.size());
  for (std::size_t q = 0; q < c.size(); ++q) contact_ends(p, c[q], &ends[2 * q]);
  const auto rattler = find_rattlers(n, c, ends);
  hist.assign(4 * nb, 0.0);
  double nonr = 0, z = 0, z1 = 0, nends = 0, flat = 0, fsum = 0, cm[3] = {}, sm[3] = {};
  for (std::size_t k = 0; k < n; ++k) nonr += !rattler[k];
  for (std::size_t q = 0; q < c.size(); ++q) {
    const bool ss = c[q].type == ContactType::SideSide;
    if (!rattler[c[q].i] && !rattler[c[q].j]) {
      z += 2.0 * (ss ? 2.0 : 1.0);
      z1 += 2.0;
    }
    const double f = std::hypot(c[q].fx, c[q].fy);
    for (int e = 0; e < 2; ++e) {
      const ContactEnd& end = ends[2 * q + e];
      nends += 1.0;
      flat += end.face != 0;
      fsum += f;
      double* h = &hist[(p.type[end.k] ? 2 : 0) * nb];
      bins.spread(end.u_lo, end.u_hi, 1.0, h);
      bins.spread(end.u_lo, end.u_hi, f, h + nb);
      for (int m = 0; m < 3; ++m) {
        const double mm = 2.0 * (m + 1);
        double cs = 0, sn = 0;
        if (end.x_hi > end.x_lo) { // average over the stretch of the flat side (Y = R)
          const double mid = 0.5 * (end.x_lo + end.x_hi), half = 0.5 * (end.x_hi - end.x_lo);
          for (int g = 0; g < 8; ++g) {
            const double th = std::atan2(end.Y, mid + half * kGLx[g]);
            cs += 0.5 * kGLw[g] * std::cos(mm * th);
            sn += 0.5 * kGLw[g] * std::sin(mm * th);
          }
        } else {
          const double th = std::atan2(end.Y, end.X);
          cs = std::cos(mm * th);
          sn = std::sin(mm * th);
        }
        cm[m] += cs;
        sm[m] += sn;
      }
    }
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  out.nonrattlers = nonr * inv_n;
  out.z_nr = z * inv_n;
  out.z_nr_once = z1 * inv_n;
  out.ends = nends * inv_n;
  out.ends_flat = flat * inv_n;
  out.force_ends = fsum * inv_n;
  for (int m = 0; m < 3; ++m) {
    out.cos_m[m] = cm[m] * inv_n;
    out.sin_m[m] = sm[m] * inv_n;
  }
  for (double& h : hist) h *= inv_n;
}

} // namespace shearjam
