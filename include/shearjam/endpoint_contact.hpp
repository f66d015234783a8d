#pragma once
// A contact law with continuous forces and torques, for energy minimisation of rod packings
// (`jam.contact_law = "endpoints"`): the harmonic law of contact_law.hpp applied to each of the
// four tip-to-spine distances of a pair (the two tips of i against spine j, the two tips of j
// against spine i) and summed, after VanderWerf et al., PRE 97, 012909 (2018), who built such a
// law for 2D spherocylinders ("circulo-lines") for exactly this purpose.
//
// Why: the paper's law acts on the shortest spine-spine distance, which for two nearly parallel
// spines is r = h - l |delta| (h the gap of the axes, delta the angle between them): the energy
// has a cusp at delta = 0 and the torque jumps by 2 F l there, so no gradient minimiser can
// bring a packing with locked parallel side-side contacts to a vanishing residual
// (studies/compression/README.md). Summing the tip terms makes both tips of an overlap act at
// once; every term is C1 in the coordinates (the distance of a point to a segment is, away from
// the segment), so the sum is.
//
// What it keeps: in 2D two non-crossing segments are closest at a tip of one of them, so the
// shortest distance is the smallest of the four terms and a pair overlaps under this law
// exactly when it overlaps under the paper's. The zero-energy configurations, hence the
// hard-particle packings at jamming (phi_J, the contact network, Z_J), are the same; only the
// stiffness of an overlap differs: tip-side contacts are one term (the paper's force exactly),
// side-side contacts two (one at each end of the overlap: statically, a line contact), tip-tip
// contacts two (the same point pair seen from either spine), disks (a = 0) four. Crossed spines
// are reported as by the paper's kernel (the run stops): no term describes them.
#include <cmath>
#include <cstdint>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/contact_law.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/geometry.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

// One tip-to-spine term: closest points c_i + s u_i and c_j + t u_j, squared distance r2.
struct TipTerm {
  double r2, s, t;
};

// The four tip-to-spine terms of spine i (centre d relative to j, ui, half-length ai) and spine
// j (centre 0, uj, aj), in the order tip +ai of i, tip -ai of i, tip +aj of j, tip -aj of j;
// crossed when the spines intersect (each one's tips strictly on opposite sides of the other's
// line, or touching).
struct TipTerms {
  TipTerm term[4];
  bool crossed;
};

inline TipTerms tip_terms(Vec2 d, Vec2 ui, double ai, Vec2 uj, double aj) {
  const double di = d.x * ui.x + d.y * ui.y, dj = d.x * uj.x + d.y * uj.y;
  const double c = ui.x * uj.x + ui.y * uj.y;
  const double xj = cross2(uj.x, uj.y, d.x, d.y), xi = cross2(ui.x, ui.y, d.x, d.y);
  const double sn = cross2(uj.x, uj.y, ui.x, ui.y);
  TipTerms r{};
  double perp[4];
  for (int k = 0; k < 2; ++k) { // tips of i against spine j
    const double sg = k == 0 ? 1.0 : -1.0;
    const double along = dj + sg * ai * c, tc = clamp_abs(along, aj);
    perp[k] = xj + sg * ai * sn;
    r.term[k] = {perp[k] * perp[k] + (along - tc) * (along - tc), sg * ai, tc};
  }
  for (int k = 0; k < 2; ++k) { // tips of j against spine i
    const double sg = k == 0 ? 1.0 : -1.0;
    const double along = sg * aj * c - di, sc = clamp_abs(along, ai);
    perp[2 + k] = -sg * aj * sn - xi;
    r.term[2 + k] = {perp[2 + k] * perp[2 + k] + (along - sc) * (along - sc), sc, sg * aj};
  }
  double rmin = r.term[0].r2;
  for (int k = 1; k < 4; ++k) rmin = std::min(rmin, r.term[k].r2);
  r.crossed = (perp[0] * perp[1] < 0.0 && perp[2] * perp[3] < 0.0) || rmin == 0.0;
  return r;
}

// The summed force on i (on j: minus it), the torques about both centres and the energy.
struct EndpointForce {
  bool crossed = false;
  int terms = 0;             // tip terms in contact (0: the pair does not touch)
  double fx = 0.0, fy = 0.0; // k_e / 2R_s
  double tau_i = 0.0, tau_j = 0.0, energy = 0.0; // k_e
};

inline EndpointForce endpoint_pair_force(Vec2 d, Vec2 ui, double ai, double Ri, Vec2 uj, double aj,
                                         double Rj) {
  EndpointForce e;
  const double dij = Ri + Rj;
  const TipTerms tt = tip_terms(d, ui, ai, uj, aj);
  if (tt.crossed) {
    e.crossed = true;
    return e;
  }
  for (const TipTerm& k : tt.term) {
    if (k.r2 >= dij * dij) continue;
    const HarmonicContact h = harmonic_contact(k.r2, std::sqrt(k.r2), dij);
    // F = c (P_i - P_j): the tip parameter is fixed and the foot's is at a minimum or a bound,
    // so the gradient of the term is that of the distance of the two points
    const double gx = h.c * (d.x + k.s * ui.x - k.t * uj.x);
    const double gy = h.c * (d.y + k.s * ui.y - k.t * uj.y);
    e.fx += gx;
    e.fy += gy;
    e.tau_i += k.s * cross2(ui.x, ui.y, gx, gy);
    e.tau_j -= k.t * cross2(uj.x, uj.y, gx, gy);
    e.energy += h.energy();
    ++e.terms;
  }
  return e;
}

// The pair loop of this law over the listed pairs (FIRE's evaluation): forces and torques into
// f, energy, virial and touching pairs into tot (contact types are not classified here: counts
// come from the paper's kernel). Blocked and vectorised (src/endpoint_forces.cpp), with the
// bits of compute_forces_endpoints_reference, the scalar loop over endpoint_pair_force.
void compute_forces_endpoints(const Particles& p, const Box& box, const NeighborList& nl,
                              ForceField& f, ForceTotals& tot);
void compute_forces_endpoints_reference(const Particles& p, const Box& box,
                                        const NeighborList& nl, ForceField& f,
                                        ForceTotals& tot);

} // namespace shearjam
