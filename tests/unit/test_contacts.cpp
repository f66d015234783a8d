// Contact statistics: the rattler rule on a hand-built contact network, contact ends on
// hand-built pairs (faces, folded angles, side-side stretches), the arc-length bins, and the
// normalisation and symmetry of P(theta) and F(theta) in a sheared run.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sheared_state.hpp"
#include "shearjam/angle_histogram.hpp"
#include "shearjam/contacts.hpp"
#include "shearjam/simulation.hpp"

using namespace shearjam;
constexpr double kPi = std::numbers::pi;

namespace {

// Contacts of two particles found by the production pair loop.
std::vector<ContactRecord> contacts_of(Particles& p, double L = 50.0) {
  Box box = Box::square(L);
  NeighborList nl(0.5);
  nl.build(p, box, 0.0);
  ForceField f;
  f.resize(p.size());
  ForceTotals tot;
  std::vector<ContactRecord> rec;
  compute_forces(p, box, nl, f, tot, true, &rec);
  return rec;
}

Particles two(double alpha_i, double alpha_j) {
  Particles p = make_bidisperse(2, 0.0, 1.0);
  p.a = {alpha_i * 0.5, alpha_j * 0.5};
  p.x = {25.0, 25.0};
  p.y = {25.0, 25.0};
  p.theta = {0.0, 0.0};
  return p;
}

} // namespace

// A disk touching a horizontal rod on its top flat side at x = 0.3 (rod frame).
TEST(ContactEnds, DiskOnFlatSideAndOnTip) {
  Particles p = two(2.0, 0.0); // rod a = 1, R = 0.5; disk R = 0.5
  p.x[1] = 25.3;
  p.y[1] = 25.0 + 0.95;
  auto rec = contacts_of(p);
  ASSERT_EQ(rec.size(), 1u);
  ContactEnd e[2];
  contact_ends(p, rec[0], e);
  const ContactEnd& rod = rec[0].i == 0 ? e[0] : e[1];
  EXPECT_EQ(rod.face, 1);
  EXPECT_NEAR(rod.X, 0.3, 1e-12);
  EXPECT_NEAR(rod.Y, 0.5, 1e-12);
  const double per = 2 * kPi * 0.5 + 4.0;
  EXPECT_NEAR(rod.u_lo, (0.5 * kPi * 0.5 + 1.0 - 0.3) / per, 1e-12);
  // the same disk below the rod: other face, folded onto the same half (x -> -x)
  p.y[1] = 25.0 - 0.95;
  rec = contacts_of(p);
  contact_ends(p, rec[0], e);
  const ContactEnd& rod2 = rec[0].i == 0 ? e[0] : e[1];
  EXPECT_EQ(rod2.face, -1);
  EXPECT_NEAR(rod2.X, -0.3, 1e-12);
  // a disk on the rod's cap at polar angle 30 degrees about the cap centre
  const double psi = kPi / 6;
  p.x[1] = 25.0 + 1.0 + 0.95 * std::cos(psi);
  p.y[1] = 25.0 + 0.95 * std::sin(psi);
  rec = contacts_of(p);
  contact_ends(p, rec[0], e);
  const ContactEnd& rod3 = rec[0].i == 0 ? e[0] : e[1];
  EXPECT_EQ(rod3.face, 0);
  EXPECT_NEAR(rod3.X, 1.0 + 0.5 * std::cos(psi), 1e-12);
  EXPECT_NEAR(rod3.u_lo, 0.5 * psi / per, 1e-12); // arc length R psi from the tip
  // rotate the whole pair by pi: the folded position is unchanged
  p.theta[0] = kPi;
  p.x[1] = 25.0 - (1.0 + 0.95 * std::cos(psi));
  p.y[1] = 25.0 - 0.95 * std::sin(psi);
  rec = contacts_of(p);
  contact_ends(p, rec[0], e);
  const ContactEnd& rod4 = rec[0].i == 0 ? e[0] : e[1];
  EXPECT_NEAR(rod4.u_lo, 0.5 * psi / per, 1e-12);
}

// Parallel rods overlapping along x in [0.4, 1]: each sees that stretch on its flat side.
TEST(ContactEnds, SideSideStretch) {
  Particles p = two(2.0, 2.0);
  p.x[1] = 25.0 + 1.4;
  p.y[1] = 25.0 + 0.9;
  const auto rec = contacts_of(p);
  ASSERT_EQ(rec.size(), 1u);
  ASSERT_EQ(rec[0].type, ContactType::SideSide);
  ContactEnd e[2];
  contact_ends(p, rec[0], e);
  EXPECT_EQ(e[0].face, 1);
  EXPECT_NEAR(e[0].x_lo, 0.4, 1e-12);
  EXPECT_NEAR(e[0].x_hi, 1.0, 1e-12);
  EXPECT_EQ(e[1].face, -1); // the lower face of particle 1, stretch [-1, -0.4] -> folded [0.4, 1]
  EXPECT_NEAR(e[1].x_lo, 0.4, 1e-12);
  EXPECT_NEAR(e[1].x_hi, 1.0, 1e-12);
  const double per = 2 * kPi * 0.5 + 4.0;
  EXPECT_NEAR(e[0].u_hi - e[0].u_lo, 0.6 / per, 1e-12);
}

// The rule on a hand-built network. Particles 1-5 are mutually in contact (rigid); 0 touches 1
// and 2 on opposite flat sides (not a rattler); 6 touches 1 and 2 on the same side (rattler);
// 7 touches only 3 (rattler); 8 touches 7, 4, 5 on caps and loses 7 (rattler, second pass);
// 9 touches 1, 2, 3 (not a rattler).
TEST(Rattlers, HandBuiltNetwork) {
  std::vector<ContactRecord> c;
  std::vector<ContactEnd> ends;
  auto add = [&](int i, int j, int face_i, int face_j) {
    c.push_back({i, j, ContactType::TipTip, 0, 0, 0, 0, 0, 0});
    ContactEnd a, b;
    a.k = i;
    a.face = face_i;
    b.k = j;
    b.face = face_j;
    ends.push_back(a);
    ends.push_back(b);
  };
  for (int i = 1; i <= 5; ++i)
    for (int j = i + 1; j <= 5; ++j) add(i, j, 0, 0);
  add(0, 1, 1, 0);
  add(0, 2, -1, 0);
  add(6, 1, 1, 0);
  add(6, 2, 1, 0);
  add(3, 7, 0, 0);
  add(7, 8, 0, 0);
  add(4, 8, 0, 0);
  add(5, 8, 0, 0);
  add(1, 9, 0, 0);
  add(2, 9, 0, 0);
  add(3, 9, 0, 0);
  const auto r = find_rattlers(10, c, ends);
  const std::vector<std::uint8_t> expect = {0, 0, 0, 0, 0, 0, 1, 1, 1, 0};
  EXPECT_EQ(r, expect);
}

// For alpha = 0.001 the flat sides are 4A / (2 pi R + 4A) of the perimeter, resolved by 17
// bins; points spaced uniformly in arc length give P = 1 in every bin.
TEST(AngleBins, ResolvesTinyFlatSidesAndUniformGivesOne) {
  const double alpha = 0.001, R = 0.5, a = alpha * R;
  const AngleBins bins(alpha);
  const auto& ue = bins.u_edges();
  const double cap = 0.5 * kPi / (2 * kPi + 4 * alpha);
  std::size_t flat_bins = 0;
  double flat = 0.0;
  for (std::size_t b = 0; b < bins.size(); ++b)
    if (ue[b] >= cap - 1e-15 && ue[b + 1] <= 0.5 - cap + 1e-15) {
      ++flat_bins;
      flat += ue[b + 1] - ue[b];
    }
  EXPECT_GE(flat_bins, 8u);
  EXPECT_NEAR(2.0 * flat, 4 * a / (2 * kPi * R + 4 * a), 1e-15);
  const auto th = bins.theta_edges();
  EXPECT_NEAR(th[48], kPi / 2 - std::atan(alpha), 1e-12);
  EXPECT_NEAR(th[48 + 17], kPi / 2 + std::atan(alpha), 1e-12);
  // uniform points along the whole perimeter, folded and binned
  std::vector<double> h(bins.size(), 0.0);
  const double per = 2 * kPi * R + 4 * a;
  const int n = 2000000;
  for (int k = 0; k < n; ++k) {
    const double l = (k + 0.5) / n * per; // from the tip, counter-clockwise
    double X, Y;
    if (l < 0.5 * kPi * R) X = a + R * std::cos(l / R), Y = R * std::sin(l / R);
    else if (l < 0.5 * kPi * R + 2 * a) X = a - (l - 0.5 * kPi * R), Y = R;
    else if (l < 1.5 * kPi * R + 2 * a) {
      const double psi = 0.5 * kPi + (l - 0.5 * kPi * R - 2 * a) / R;
      X = -a + R * std::cos(psi), Y = R * std::sin(psi);
    } else if (l < 1.5 * kPi * R + 4 * a) X = -a + (l - 1.5 * kPi * R - 2 * a), Y = -R;
    else {
      const double psi = 1.5 * kPi + (l - 1.5 * kPi * R - 4 * a) / R;
      X = a + R * std::cos(psi), Y = R * std::sin(psi);
    }
    if (Y < 0 || (Y == 0 && X < 0)) X = -X, Y = -Y;
    h[bins.bin_of(AngleBins::arc_of(X, Y, a, R))] += 1.0 / n;
  }
  for (std::size_t b = 0; b < bins.size(); ++b) {
    const double P = h[b] / (2.0 * (ue[b + 1] - ue[b]));
    EXPECT_NEAR(P, 1.0, 2e-3 + 2.0 / (n * 2.0 * (ue[b + 1] - ue[b]))) << b; // +-1 point per bin
  }
}

TEST(ContactOrder, DirectionConventions) {
  EXPECT_NEAR(contact_direction_deg(std::cos(kPi), std::sin(kPi), 2), 90.0, 1e-12);    // flat
  EXPECT_NEAR(contact_direction_deg(1.0, 0.0, 2), 180.0, 1e-12);                       // tips
  EXPECT_NEAR(contact_direction_deg(std::cos(2 * kPi), std::sin(2 * kPi), 4), 90.0, 1e-9);
  EXPECT_NEAR(contact_direction_deg(std::cos(3 * kPi), std::sin(3 * kPi), 6), 90.0, 1e-9);
}

// In a sheared dense run: P and F normalised (Eq. 38, 43) to 1e-12; the two halves of the
// surface, theta in [0, pi) and [pi, 2 pi), hold the same distribution within the errors
// (P(theta) = P(theta + pi), the symmetry the folding relies on); C_m in [0, 1].
// Not tested: the mirror symmetry P(theta) = P(pi - theta). Shear breaks it for aligned rods
// (contacts gather along the compression axis, ~135 degrees from the flow, i.e. ~135 - theta2
// from the spine); measured chi2/dof of P(theta) vs P(pi - theta): 13 at alpha = 1, phi = 0.86,
// 26 at phi = 0.93 (N = 256, strain 12, discard 4).
TEST(ContactAngles, NormalisedAndHeadTailSymmetricInShear) {
  System s = testing_support::sheared(256, 1.0, 0.86, 1e-3, 2000);
  AngleHistogram acc, halves;
  const AngleBins& bins = s.sampler.angle_bins();
  const std::size_t nb = bins.size();
  Sample smp;
  std::vector<double> h(4 * nb);
  for (int k = 0; k < 400; ++k) { // 400 samples, 125 steps (0.0025 strain) apart
    for (int q = 0; q < 124; ++q) s.advance(nullptr);
    s.advance(&smp);
    acc.add(s.sampler.histogram());
    // the same contacts, the upper and the lower half of the surface kept apart
    std::fill(h.begin(), h.end(), 0.0);
    const auto& rec = s.sampler.contacts();
    for (const auto& c : rec) {
      ContactEnd e[2];
      contact_ends(s.particles, c, e);
      for (const auto& end : e) bins.spread(end.u_lo, end.u_hi, 1.0, &h[end.folded ? 2 * nb : 0]);
    }
    halves.add(h);
  }
  const auto r = acc.result(bins);
  const auto& ue = bins.u_edges();
  for (int sp = 0; sp < 3; ++sp) {
    double P1 = 0, F1 = 0;
    for (std::size_t b = 0; b < nb; ++b) {
      P1 += 2.0 * r.P[sp][b] * (ue[b + 1] - ue[b]);
      F1 += 2.0 * r.F[sp][b] * (ue[b + 1] - ue[b]);
    }
    EXPECT_NEAR(P1, 1.0, 1e-12) << sp;
    EXPECT_NEAR(F1, 1.0, 1e-12) << sp;
  }
  const auto hr = halves.result(bins);
  double chi2 = 0;
  int dof = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const double d = hr.P[0][b] - hr.P[1][b];
    const double e2 = hr.P_err[0][b] * hr.P_err[0][b] + hr.P_err[1][b] * hr.P_err[1][b];
    if (e2 > 0) {
      chi2 += d * d / e2;
      ++dof;
    }
  }
  EXPECT_GT(dof, 80);
  std::printf("head-tail chi2/dof = %.3f over %d bins\n", chi2 / dof, dof);
  // The halves of one configuration are positively correlated, so chi2/dof sits below 1 for a
  // correct code once the errors are converged (measured 0.59 with 4000 samples over strain
  // 10); this short run (strain 1, its errors underestimated) gives 1.62, deterministically.
  // A folding or face error shows up as chi2/dof of order 10 or more.
  EXPECT_LT(chi2 / dof, 2.0) << "P(theta) != P(theta + pi): chi2/dof = " << chi2 / dof;
  EXPECT_GT(smp.ends, 0.0);
  for (int m = 0; m < 3; ++m) {
    const double Cm = contact_order(smp.cos_m[m], smp.sin_m[m], smp.ends);
    EXPECT_GE(Cm, 0.0);
    EXPECT_LE(Cm, 1.0 + 1e-12);
  }
}
