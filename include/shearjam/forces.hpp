#pragma once
// The pair loop: elastic forces, torques, energy, elastic stress and contact counts over the
// neighbour list, written once. The shape (disk or rod) is chosen at run time, once per call,
// and compiled into separate loops so no branch or virtual call sits inside the pair loop.
#include <cstdint>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

// Per-particle elastic force and torque (output of the pair loop), plus scratch.
struct ForceField {
  std::vector<double> fx, fy, tau; // elastic force (k_e/2R_s) and torque (k_e) on each particle
  std::vector<double> ux, uy;      // spine directions cos(theta), sin(theta) (scratch)
  void resize(std::size_t n) {
    for (auto* v : {&fx, &fy, &tau, &ux, &uy}) v->assign(n, 0.0);
  }
};

// Totals of one evaluation.
struct ForceTotals {
  double virial[4] = {0, 0, 0, 0}; // sum over contacts of d_ij (x) F_ij, row-major xx,xy,yx,yy
  double energy = 0.0;             // total elastic energy (k_e)
  std::int64_t contacts = 0;       // contacting pairs
  std::int64_t by_type[3] = {0, 0, 0}; // tip-tip, tip-side, side-side
  std::int64_t crossed = 0;        // pairs whose spines intersect (blow-up)
  std::int32_t crossed_i = -1, crossed_j = -1; // first crossing pair found
};

// Evaluates all contacts of the listed pairs. p_el = virial / L^2 (Eq. 20). With
// want_totals = false only forces and torques are computed (the Heun predictor stage).
void compute_forces(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
                    ForceTotals& tot, bool want_totals = true);

} // namespace shearjam
