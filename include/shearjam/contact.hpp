#pragma once
// One-sided harmonic contact between two spherocylinders (paper Eq. 4, 5, 7).
// Units: k_e = 1 (energy), lengths in 2R_s, forces in k_e / (2R_s).
#include "shearjam/contact_law.hpp"
#include "shearjam/geometry.hpp"

namespace shearjam {

struct PairForce {
  bool contact = false;  // r < dij
  bool crossed = false;  // spines intersect: the normal is undefined (blow-up)
  ContactType type = ContactType::TipTip;
  double r = 0.0;        // spine-spine distance
  double s = 0.0, t = 0.0; // closest points along the spines (see SpineGeometry)
  double fx = 0.0, fy = 0.0; // elastic force on i (on j it is -F), Eq. 5
  double tau_i = 0.0, tau_j = 0.0; // elastic torques about the centres, Eq. 7
  double energy = 0.0;   // pair energy (k_e/2)(1 - r/dij)^2, the pair counted once
};

// Elastic interaction of i (centre d relative to j, spine ui, half-length ai, radius Ri) with j
// (centre 0, uj, aj, Rj). The force acts along the normal from the closest point of spine j to
// that of spine i, at the contact point a distance (Ri/dij) r from spine i; the torque is
// (contact point - centre) x F, which equals s u_i x F because the two differ along F.
// Energy per pair is (k_e/2)(1 - r/dij)^2 so that F = -grad U exactly (Eq. 4 with each pair
// counted once; Eq. 5 fixes the normalisation).
// classify = false skips the contact type (left TipTip) except for nearly parallel spines,
// where the side-side midpoint rule changes the force: the force is identical either way.
inline PairForce pair_force(Vec2 d, Vec2 ui, double ai, double Ri, Vec2 uj, double aj, double Rj,
                            bool classify = true) {
  PairForce p;
  const double dij = Ri + Rj;
  SpineGeometry g = spine_distance(d, ui, ai, uj, aj);
  if (g.crossed) {
    p.crossed = true;
    p.contact = true;
    return p;
  }
  if (g.r2 >= dij * dij) return p;
  if (classify || std::abs(cross2(ui.x, ui.y, uj.x, uj.y)) <= kParallelTolerance)
    p.type = classify_contact(d, ui, ai, uj, aj, dij, g);
  if (g.r2 >= dij * dij) return p; // the parallel-midpoint point can sit a hair further away
  p.contact = true;
  p.r = std::sqrt(g.r2);
  p.s = g.s;
  p.t = g.t;
  // F = c (P_i - P_j), the contact law of contact_law.hpp
  const HarmonicContact h = harmonic_contact(g.r2, p.r, dij);
  const double c = h.c;
  p.fx = c * (d.x + g.s * ui.x - g.t * uj.x);
  p.fy = c * (d.y + g.s * ui.y - g.t * uj.y);
  p.tau_i = g.s * cross2(ui.x, ui.y, p.fx, p.fy);
  p.tau_j = -g.t * cross2(uj.x, uj.y, p.fx, p.fy);
  p.energy = h.energy();
  return p;
}

} // namespace shearjam
