#pragma once
// Mechanical equilibrium of a packing whose parallel side-side contacts are line contacts.
//
// The model's contact force acts at one point (paper Sec. II A: the closest points of the
// spines; midway along the overlap when the spines are parallel to 1e-8). Its energy therefore
// has a cusp at parallel side-side contacts: the contact point jumps from one end of the overlap
// to the other as theta_i - theta_j changes sign, and so do the torques. A jammed packing locks
// such contacts at exactly parallel, where the gradient does not vanish and a force tolerance
// cannot be met (studies/compression/README.md). At the cusp the equilibrium condition of the
// non-smooth energy is that some choice of the contact point of each parallel side-side
// contact, anywhere along its overlap, balances every torque — the line contact that the
// paper's rule "count a side-side contact twice" expresses (it carries a force and a torque).
//
// line_contact_residual() makes that choice: it minimises sum_i tau_i^2 / I_i over the contact
// points s_c in [overlap of c] of the contacts with |sin(theta_i - theta_j)| <= parallel_tol
// (moving the point of contact c by ds changes tau_i by ds (u_i x F_c) and tau_j by the
// opposite; a bounded convex least-squares problem, solved by cyclic coordinate descent to
// convergence), and returns the largest generalised force max_i max(|F_i|, |tau_i|/sqrt(I_i))
// after it, the measure of fire.hpp's max_generalized_force.
#include <vector>

#include "shearjam/forces.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

struct LineResidual {
  double max_force = 0.0; // largest generalised force with the line contacts (k_e / 2R_s)
  int line_contacts = 0;  // parallel side-side contacts treated as lines
};

// p: the configuration; f: its forces and torques (compute_forces), rec: its contacts (the
// sampled evaluation's records). parallel_tol: |sin dtheta| below which a side-side contact is
// a line (the minimisers leave locked contacts within ~1e-8 of parallel; 1e-6 leaves margin
// and is far below any contact that is not locked).
LineResidual line_contact_residual(const Particles& p, const ForceField& f,
                                   const std::vector<ContactRecord>& rec,
                                   double parallel_tol = 1e-6);

} // namespace shearjam
