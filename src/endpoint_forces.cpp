// The minimiser's pair loop (jam.contact_law = "endpoints"): a blocked, vectorised kernel for
// FIRE (nearly all of a compression's time) and the scalar loop it is tested against bit for
// bit (tests/unit/test_endpoint_contact.cpp). The blocked kernel evaluates the four tip terms
// of every pair without a branch, with the expressions of tip_terms and endpoint_pair_force in
// the same order; a term or a pair that the scalar loop skips adds exact zeros instead (a sum
// that starts at +0 never becomes -0, and x + (+-0) = x), so every sum has the scalar bits.
#include <algorithm>

#include "pair_blocks.hpp"
#include "shearjam/endpoint_contact.hpp"
#include "shearjam/multiversion.hpp"

namespace shearjam {
namespace {

constexpr std::size_t B = detail::kPairBlock;

// Per-pair inputs (minimum-imaged in place) and results of one block.
struct EndpointBlock {
  detail::RodScratch in;
  alignas(64) double reach[B]; // a_i + a_j + R_i + R_j, summed as the scalar loop sums it
  alignas(64) double fx[B], fy[B], ti[B], tj[B], energy[B], terms[B], crossed[B];
};

// Loads a block from the packed particles: rod_load, plus the reach of the scalar loop's
// pre-test, ((a_i + a_j) + R_i) + R_j.
__attribute__((always_inline)) inline void load(std::size_t m, const std::int32_t* __restrict I,
                                                const std::int32_t* __restrict J,
                                                const PackedParticle* __restrict pk,
                                                EndpointBlock& b) {
  detail::rod_load(m, I, J, pk, b.in);
  for (std::size_t q = 0; q < m; ++q) {
    const PackedParticle &pi = pk[I[q]], &pj = pk[J[q]];
    b.reach[q] = pi.a + pj.a + pi.R + pj.R;
  }
}

// One tip term of a pair added to the pair's sums, masked by ok (1: the pair is in reach and
// not crossed, 0: it adds nothing). Masks are 0/1 doubles feeding selects, not bools and
// branches, so that the whole loop vectorises (as rod_block).
struct TermSums {
  double fx = 0.0, fy = 0.0, ti = 0.0, tj = 0.0, energy = 0.0, terms = 0.0;
};
__attribute__((always_inline)) inline void add_term(double r2, double s, double t, double dx,
                                                    double dy, double uix, double uiy,
                                                    double ujx, double ujy, double dij, double ok,
                                                    TermSums& e) {
  const double on = ok * (r2 < dij * dij ? 1.0 : 0.0);
  const double r2s = r2 > 0.0 ? r2 : 1.0; // r2 = 0 is a crossing (masked): no 0/0
  const HarmonicContact h = harmonic_contact(r2s, std::sqrt(r2s), dij);
  const double c = on > 0.0 ? h.c : 0.0;
  const double gx = c * (dx + s * uix - t * ujx);
  const double gy = c * (dy + s * uiy - t * ujy);
  e.fx += gx;
  e.fy += gy;
  e.ti += s * cross2(uix, uiy, gx, gy);
  e.tj -= t * cross2(ujx, ujy, gx, gy);
  e.energy += on > 0.0 ? h.energy() : 0.0;
  e.terms += on;
}

// tip_terms and endpoint_pair_force for every pair of a block, in one branch-free loop.
__attribute__((always_inline)) inline void evaluate(int m, ImageBox im, EndpointBlock& b) {
  detail::RodScratch& s = b.in;
  for (int q = 0; q < m; ++q) {
    double dx = s.dx[q], dy = s.dy[q];
    Box::minimum_image(dx, dy, im);
    s.dx[q] = dx;
    s.dy[q] = dy;
    const double uix = s.uxi[q], uiy = s.uyi[q], ujx = s.uxj[q], ujy = s.uyj[q];
    const double ai = s.ai[q], aj = s.aj[q], dij = s.d[q];
    const double di = dx * uix + dy * uiy, dj = dx * ujx + dy * ujy;
    const double c = uix * ujx + uiy * ujy;
    const double xj = cross2(ujx, ujy, dx, dy), xi = cross2(uix, uiy, dx, dy);
    const double sn = cross2(ujx, ujy, uix, uiy);
    // tips +ai, -ai of i against spine j; tips +aj, -aj of j against spine i (sg * a exact)
    const double al0 = dj + ai * c, al1 = dj + -ai * c;
    const double t0 = clamp_abs(al0, aj), t1 = clamp_abs(al1, aj);
    const double p0 = xj + ai * sn, p1 = xj + -ai * sn;
    const double r0 = p0 * p0 + (al0 - t0) * (al0 - t0), r1 = p1 * p1 + (al1 - t1) * (al1 - t1);
    const double al2 = aj * c - di, al3 = -aj * c - di;
    const double s2 = clamp_abs(al2, ai), s3 = clamp_abs(al3, ai);
    const double p2 = -aj * sn - xi, p3 = aj * sn - xi;
    const double r2 = p2 * p2 + (al2 - s2) * (al2 - s2), r3 = p3 * p3 + (al3 - s3) * (al3 - s3);
    const double rmin = std::min(std::min(std::min(r0, r1), r2), r3);
    const double crossed =
        (p0 * p1 < 0.0 ? 1.0 : 0.0) * (p2 * p3 < 0.0 ? 1.0 : 0.0) + (rmin == 0.0 ? 1.0 : 0.0);
    const double near = dx * dx + dy * dy < b.reach[q] * b.reach[q] ? 1.0 : 0.0;
    const double ok = crossed > 0.0 ? 0.0 : near;
    TermSums e;
    add_term(r0, ai, t0, dx, dy, uix, uiy, ujx, ujy, dij, ok, e);
    add_term(r1, -ai, t1, dx, dy, uix, uiy, ujx, ujy, dij, ok, e);
    add_term(r2, s2, aj, dx, dy, uix, uiy, ujx, ujy, dij, ok, e);
    add_term(r3, s3, -aj, dx, dy, uix, uiy, ujx, ujy, dij, ok, e);
    b.fx[q] = e.fx, b.fy[q] = e.fy, b.ti[q] = e.ti, b.tj[q] = e.tj;
    b.energy[q] = e.energy, b.terms[q] = e.terms;
    b.crossed[q] = crossed > 0.0 ? near : 0.0;
  }
}

SHEARJAM_MULTIVERSION void endpoints_blocked(const Particles& p, const Box& box,
                                             const NeighborList& nl, ForceField& f,
                                             ForceTotals& tot) {
  EndpointBlock b;
  const std::int32_t *first = nl.first().data(), *nbr = nl.nbr().data();
  double *fx = f.fx.data(), *fy = f.fy.data(), *tau = f.tau.data();
  detail::pack_rods(0, p.size(), p.x.data(), p.y.data(), f.ux.data(), f.uy.data(),
                    detail::spine_column(p, f.species), detail::radius_column(p, f.species),
                    f.pack.data());
  const ImageBox im = box.image();
  double vir[4] = {0, 0, 0, 0}, energy = 0.0;
  std::int64_t contacts = 0;
  for (std::size_t k0 = 0, np = nl.pairs(); k0 < np; k0 += B) {
    const std::size_t m = std::min(B, np - k0);
    const std::int32_t *I = first + k0, *J = nbr + k0;
    load(m, I, J, f.pack.data(), b);
    evaluate(static_cast<int>(m), im, b);
    for (std::size_t q = 0; q < m; ++q) { // in pair order, as the scalar loop
      const std::int32_t i = I[q], j = J[q];
      if (b.crossed[q] != 0.0) [[unlikely]] {
        if (tot.crossed++ == 0) tot.crossed_i = i, tot.crossed_j = j;
        continue;
      }
      const double gx = b.fx[q], gy = b.fy[q], dx = b.in.dx[q], dy = b.in.dy[q];
      fx[i] += gx, fy[i] += gy, tau[i] += b.ti[q];
      fx[j] -= gx, fy[j] -= gy, tau[j] += b.tj[q];
      vir[0] += dx * gx, vir[1] += dx * gy, vir[2] += dy * gx, vir[3] += dy * gy;
      energy += b.energy[q];
      contacts += b.terms[q] > 0.0;
    }
  }
  for (int k = 0; k < 4; ++k) tot.virial[k] = vir[k];
  tot.energy = energy;
  tot.contacts = contacts;
}

void prepare(const Particles& p, ForceField& f, ForceTotals& tot) {
  tot = ForceTotals{};
  std::fill(f.fx.begin(), f.fx.end(), 0.0);
  std::fill(f.fy.begin(), f.fy.end(), 0.0);
  std::fill(f.tau.begin(), f.tau.end(), 0.0);
  spine_directions(p, f);
  if (f.disks) { // spine directions are not filled for disks; every direction serves
    std::fill(f.ux.begin(), f.ux.end(), 1.0);
    std::fill(f.uy.begin(), f.uy.end(), 0.0);
  }
}

} // namespace

void compute_forces_endpoints(const Particles& p, const Box& box, const NeighborList& nl,
                              ForceField& f, ForceTotals& tot) {
  prepare(p, f, tot);
  if (f.pack.size() != p.size()) f.pack.resize(p.size()); // once per run, not per iteration
  endpoints_blocked(p, box, nl, f, tot);
}

void compute_forces_endpoints_reference(const Particles& p, const Box& box,
                                        const NeighborList& nl, ForceField& f,
                                        ForceTotals& tot) {
  prepare(p, f, tot);
  const std::int32_t *start = nl.start().data(), *nbr = nl.nbr().data();
  const ImageBox b = box.image();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 ui{f.ux[i], f.uy[i]};
    for (std::int32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::int32_t j = nbr[k];
      double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      Box::minimum_image(dx, dy, b);
      const double reach = p.a[i] + p.a[j] + p.R[i] + p.R[j];
      if (dx * dx + dy * dy >= reach * reach) continue;
      const EndpointForce e =
          endpoint_pair_force({dx, dy}, ui, p.a[i], p.R[i], {f.ux[j], f.uy[j]}, p.a[j], p.R[j]);
      if (e.crossed) {
        if (tot.crossed++ == 0) {
          tot.crossed_i = static_cast<std::int32_t>(i);
          tot.crossed_j = j;
        }
        continue;
      }
      if (e.terms == 0) continue;
      f.fx[i] += e.fx;
      f.fy[i] += e.fy;
      f.tau[i] += e.tau_i;
      f.fx[j] -= e.fx;
      f.fy[j] -= e.fy;
      f.tau[j] += e.tau_j;
      tot.virial[0] += dx * e.fx;
      tot.virial[1] += dx * e.fy;
      tot.virial[2] += dy * e.fx;
      tot.virial[3] += dy * e.fy;
      tot.energy += e.energy;
      ++tot.contacts;
    }
  }
}

} // namespace shearjam
