// The tip-to-spine contact law of the minimiser (endpoint_contact.hpp): its geometry against the
// paper's spine distance, its forces against finite differences of its energy, continuity of
// the torque where the paper's law has its cusp (parallel side-side contacts), its pair loop
// against an all-pairs sum, and FIRE on a packing the paper's law cannot bring to rest.
#include <gtest/gtest.h>

#include <cmath>

#include "shearjam/compression.hpp"
#include "shearjam/contact.hpp"
#include "shearjam/endpoint_contact.hpp"
#include "shearjam/fire.hpp"
#include "shearjam/init.hpp"
#include "shearjam/random.hpp"
#include "shearjam/shape.hpp"
#include "shearjam/simulation.hpp"

using namespace shearjam;

namespace {

Vec2 dir(double th) {
  return {std::cos(th), std::sin(th)};
}

struct Pair {
  double xi, yi, thi, xj, yj, thj, ai, Ri, aj, Rj;
  EndpointForce force() const {
    return endpoint_pair_force({xi - xj, yi - yj}, dir(thi), ai, Ri, dir(thj), aj, Rj);
  }
};

// Central differences, h = 1e-6: truncation ~h^2 U''' ~ 1e-12 and round-off ~1e-16/h = 1e-10
// against forces of ~1e-2; 1e-8 absolute is two decades above both. Each term is C1 only
// where a foot crosses a spine's end, where the difference is still exact to O(h).
double fd(Pair p, double Pair::*var, double h = 1e-6) {
  Pair a = p, b = p;
  a.*var += h;
  b.*var -= h;
  return (a.force().energy - b.force().energy) / (2.0 * h);
}

} // namespace

// The smallest of the four tip terms is the paper's shortest spine distance, and both kernels
// agree on which pairs cross, over random pairs of every shape (independent code paths:
// spine_distance is branch-free and picks its minimum by comparisons).
TEST(EndpointContact, SmallestTermIsTheSpineDistance) {
  Rng rng(7);
  int crossed = 0;
  for (int n = 0; n < 20000; ++n) {
    const double ai = 2.0 * rng.uniform(), aj = n % 5 == 0 ? 0.0 : 2.0 * rng.uniform();
    const Vec2 d{6.0 * rng.uniform() - 3.0, 6.0 * rng.uniform() - 3.0};
    const Vec2 ui = dir(6.3 * rng.uniform()), uj = dir(6.3 * rng.uniform());
    const SpineGeometry g = spine_distance(d, ui, ai, uj, aj);
    const TipTerms t = tip_terms(d, ui, ai, uj, aj);
    ASSERT_EQ(g.crossed, t.crossed) << n;
    crossed += t.crossed;
    if (t.crossed) continue;
    double m = t.term[0].r2;
    for (const TipTerm& k : t.term) m = std::min(m, k.r2);
    ASSERT_NEAR(m, g.r2, 1e-13 * (1.0 + g.r2)) << n;
  }
  EXPECT_GT(crossed, 100); // the crossing branch was exercised
}

// F = -grad U in x, y, theta of both particles: tip-side (one term), side-side (three: both
// tips of the overlap, and the far tip of i still within reach of j's end), tip-tip (two: the
// same points seen from both spines), a disk on a rod (three: the disk's two coincident tips on
// the spine, and the rod's near tip on the disk).
TEST(EndpointContact, ForcesAreMinusTheGradient) {
  const Pair cases[] = {
      {0.3, 2.7, M_PI / 2 + 0.2, 0.0, 0.0, 0.1, 2.0, 0.5, 2.0, 0.7}, // tip-side
      {0.4, 1.1, 0.03, 0.0, 0.0, -0.02, 2.0, 0.5, 2.0, 0.7},         // side-side
      {2.0 + 2.0 * std::cos(1.0) + 0.35, 2.0 * std::sin(1.0) + 0.1, 1.0, 0, 0, 0.05, 2.0, 0.5, 2.0,
       0.5},                                              // tip-tip
      {0.7, 0.9, 0.0, 0.0, 0.0, 0.4, 0.0, 0.5, 1.5, 0.7}, // disk on a rod
  };
  const int expect_terms[] = {1, 3, 2, 3};
  for (int c = 0; c < 4; ++c) {
    const Pair& p = cases[c];
    const EndpointForce f = p.force();
    ASSERT_FALSE(f.crossed) << c;
    EXPECT_EQ(f.terms, expect_terms[c]) << c;
    ASSERT_GT(f.energy, 1e-6) << c;
    const double tol = 1e-8;
    EXPECT_NEAR(f.fx, -fd(p, &Pair::xi), tol) << c;
    EXPECT_NEAR(f.fy, -fd(p, &Pair::yi), tol) << c;
    EXPECT_NEAR(-f.fx, -fd(p, &Pair::xj), tol) << c;
    EXPECT_NEAR(-f.fy, -fd(p, &Pair::yj), tol) << c;
    EXPECT_NEAR(f.tau_i, -fd(p, &Pair::thi), tol) << c;
    EXPECT_NEAR(f.tau_j, -fd(p, &Pair::thj), tol) << c;
  }
}

// A single tip on a flat side is the paper's contact exactly (same point pair, same law).
TEST(EndpointContact, TipOnSideIsThePapersContact) {
  const Pair p{0.3, 2.7, M_PI / 2 + 0.2, 0.0, 0.0, 0.1, 2.0, 0.5, 2.0, 0.7};
  const EndpointForce e = p.force();
  const PairForce q =
      pair_force({p.xi - p.xj, p.yi - p.yj}, dir(p.thi), p.ai, p.Ri, dir(p.thj), p.aj, p.Rj);
  ASSERT_EQ(q.type, ContactType::TipSide);
  EXPECT_EQ(e.terms, 1);
  EXPECT_DOUBLE_EQ(e.fx, q.fx);
  EXPECT_DOUBLE_EQ(e.fy, q.fy);
  EXPECT_DOUBLE_EQ(e.tau_i, q.tau_i);
  EXPECT_DOUBLE_EQ(e.tau_j, q.tau_j);
  EXPECT_DOUBLE_EQ(e.energy, q.energy);
}

// The point of the law: rod i lies on rod j (axes 0.95 apart, d_ij = 1, both spines fully
// overlapping), j turned by +-eps. The paper's torque on j jumps between about -+F a (its
// contact point jumps from one end of the overlap to the other); the endpoint sum's torque is
// continuous: linear in eps with the rotational stiffness of its four tip terms, each
// a^2 k_e / d^2 = 4 per unit angle, so tau(+eps) - tau(-eps) = 32 eps (to O(eps^2) and the
// O(F) geometric term: 1%).
TEST(EndpointContact, TorqueIsContinuousAtParallelContacts) {
  const double a = 2.0, gap = 0.95;
  for (double eps : {1e-4, 1e-6, 1e-7}) {
    double paper[2], ends[2];
    for (int k = 0; k < 2; ++k) {
      const double th = k == 0 ? eps : -eps;
      const Vec2 d{0.0, gap};
      paper[k] = pair_force(d, dir(0.0), a, 0.5, dir(th), a, 0.5).tau_j;
      ends[k] = endpoint_pair_force(d, dir(0.0), a, 0.5, dir(th), a, 0.5).tau_j;
    }
    const double F = 1.0 - gap; // (1 - r/d)/d with d = 1
    EXPECT_NEAR(std::abs(paper[0] - paper[1]), 2.0 * F * a, 1e-3) << eps;
    EXPECT_NEAR(std::abs(ends[0] - ends[1]) / eps, 32.0, 0.32) << eps;
  }
}

// The pair loop over the neighbour list equals the sum of endpoint_pair_force over all pairs
// (O(N^2), minimum image by hand), for a dense random rod packing in a sheared box.
TEST(EndpointContact, LoopMatchesAllPairs) {
  Particles p = make_bidisperse(64, 1.0, 1.4);
  Box box = Box::square(11.0, 0.3);
  Rng rng(3);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = 11.0 * rng.uniform();
    p.y[i] = 11.0 * rng.uniform();
    p.theta[i] = 6.3 * rng.uniform();
  }
  NeighborList nl(0.3);
  nl.build(p, box, 0.3);
  ForceField f;
  f.resize(p.size());
  ForceTotals tot;
  compute_forces_endpoints(p, box, nl, f, tot);
  std::vector<double> fx(p.size()), fy(p.size()), tau(p.size());
  double energy = 0.0;
  std::int64_t touching = 0, crossed = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      box.minimum_image(dx, dy);
      const EndpointForce e = endpoint_pair_force({dx, dy}, dir(p.theta[i]), p.a[i], p.R[i],
                                                  dir(p.theta[j]), p.a[j], p.R[j]);
      crossed += e.crossed;
      if (e.crossed || e.terms == 0) continue;
      ++touching;
      fx[i] += e.fx, fy[i] += e.fy, tau[i] += e.tau_i;
      fx[j] -= e.fx, fy[j] -= e.fy, tau[j] += e.tau_j;
      energy += e.energy;
    }
  EXPECT_EQ(tot.crossed, crossed);
  EXPECT_EQ(tot.contacts, touching);
  EXPECT_GT(touching, 30);
  EXPECT_NEAR(tot.energy, energy, 1e-12 * energy);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(f.fx[i], fx[i], 1e-12) << i;
    EXPECT_NEAR(f.fy[i], fy[i], 1e-12) << i;
    EXPECT_NEAR(f.tau[i], tau[i], 1e-12) << i;
  }
}

namespace {

// A rod packing compressed well above jamming (alpha = 1, N = 64, phi 0.60 -> 0.90 in steps of
// 0.02), minimised with the endpoint law at each step; returns the last minimisation.
FireResult compressed_packing(Particles& p, Box& box, NeighborList& nl, ForceField& f) {
  p = make_bidisperse(64, 1.0, 1.4);
  box = Box::square(box_length_for(p, 0.6));
  place_random(p, box, 5, kPlacementGap);
  FireParams fp;
  fp.law = MinimiserLaw::Endpoints;
  fp.force_tol = 1e-13;
  fp.max_iterations = 400000;
  FireResult r;
  for (double phi = 0.62; phi < 0.905; phi += 0.02) {
    rescale_to(p, box, nl, phi);
    r = fire_minimize(p, box, nl, 0.0, f, fp);
    if (!r.converged) break;
  }
  return r;
}

} // namespace

// Under the endpoint sum every minimisation reaches a residual of 1e-13 and the final packing
// keeps its overlaps (a jammed minimum); from the same packing the paper's law, without the
// line test, ends its budget far from rest, at its cusps.
TEST(EndpointContact, FireBringsAJammedRodPackingToRest) {
  Particles p;
  Box box = Box::square(1.0);
  NeighborList nl(default_skin(1.0));
  ForceField f;
  const FireResult r = compressed_packing(p, box, nl, f);
  ASSERT_TRUE(r.converged);
  EXPECT_LT(r.max_force, 1e-13);
  EXPECT_GT(r.energy / 64.0, 1e-6); // well above any jamming window
  FireParams fp;
  fp.force_tol = 1e-13;
  fp.law = MinimiserLaw::Paper;
  fp.max_iterations = 100000;
  const FireResult q = fire_minimize(p, box, nl, 0.0, f, fp);
  EXPECT_FALSE(q.converged);
  EXPECT_GT(q.max_force, 1e-8);
}

// force_scale_energy = e: converged once the residual is below force_tol sqrt(E/(N e)), the
// relative accuracy force_tol has at E/N = e. From the jammed packing above, squeezed by 1e-4
// in phi (E/N ~ 1e-5), the scaled criterion stops where the residual is still above force_tol,
// in fewer iterations than the absolute one, and both end in the same minimum to within the
// scaled tolerance's reach.
TEST(Fire, ToleranceScalesWithTheEnergy) {
  Particles p;
  Box box = Box::square(1.0);
  NeighborList nl(default_skin(1.0));
  ForceField f;
  ASSERT_TRUE(compressed_packing(p, box, nl, f).converged);
  rescale_to(p, box, nl, 0.9001);
  const Particles start = p;
  FireParams fp;
  fp.law = MinimiserLaw::Endpoints;
  fp.force_tol = 1e-13;
  fp.max_iterations = 400000;
  const FireResult strict = fire_minimize(p, box, nl, 0.0, f, fp);
  ASSERT_TRUE(strict.converged);
  const double e = 2e-16;
  const double scaled_tol = 1e-13 * std::sqrt(strict.energy / (64.0 * e));
  p = start;
  nl.invalidate();
  fp.force_scale_energy = e;
  const FireResult scaled = fire_minimize(p, box, nl, 0.0, f, fp);
  ASSERT_TRUE(scaled.converged);
  EXPECT_LT(scaled.max_force, 1.01 * scaled_tol);
  EXPECT_GT(scaled.max_force, 1e-13);
  EXPECT_LT(scaled.iterations, strict.iterations);
  EXPECT_NEAR(scaled.energy, strict.energy, 1e-6 * strict.energy);
}

// The blocked, vectorised kernel FIRE uses has the bits of the scalar reference loop, for every
// shape (disks through the four coincident terms, small and large alpha), with pairs out of
// reach, touching in every way, exactly parallel (copied angles) and crossing (the first
// crossing in pair order is the one reported). Exact equality: the blocked kernel promises the
// same operations in the same order, so any difference is a bug, not rounding.
TEST(EndpointContact, BlockedKernelHasTheReferenceBits) {
  for (const double alpha : {0.0, 0.01, 1.0, 4.0}) {
    for (const double L : {9.0 * (1.0 + alpha), 12.0 * (1.0 + alpha)}) { // dense, less dense
      Particles p = make_bidisperse(64, alpha, 1.4);
      Box box = Box::square(L, 0.3);
      Rng rng(7);
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.x[i] = L * rng.uniform();
        p.y[i] = L * rng.uniform();
        p.theta[i] = i % 5 == 0 && i > 0 ? p.theta[i - 1] : 6.3 * rng.uniform();
      }
      NeighborList nl(0.3);
      nl.build(p, box, 0.3);
      ForceField f, g;
      f.resize(p.size());
      g.resize(p.size());
      ForceTotals a, b;
      compute_forces_endpoints(p, box, nl, f, a);
      compute_forces_endpoints_reference(p, box, nl, g, b);
      SCOPED_TRACE(testing::Message() << "alpha " << alpha << " L " << L);
      EXPECT_GT(b.contacts, 10);
      if (alpha > 0.5) {
        EXPECT_GT(b.crossed, 0); // the crossing path is taken
      }
      EXPECT_EQ(a.contacts, b.contacts);
      EXPECT_EQ(a.crossed, b.crossed);
      EXPECT_EQ(a.crossed_i, b.crossed_i);
      EXPECT_EQ(a.crossed_j, b.crossed_j);
      EXPECT_EQ(a.energy, b.energy);
      for (int k = 0; k < 4; ++k) EXPECT_EQ(a.virial[k], b.virial[k]) << k;
      for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_EQ(f.fx[i], g.fx[i]) << i;
        EXPECT_EQ(f.fy[i], g.fy[i]) << i;
        EXPECT_EQ(f.tau[i], g.tau[i]) << i;
        EXPECT_FALSE(std::signbit(f.fx[i]) != std::signbit(g.fx[i])) << i;
      }
    }
  }
}
