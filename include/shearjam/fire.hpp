#pragma once
// Energy minimisation to mechanical equilibrium with FIRE 2.0 (Bitzek et al., PRL 97, 170201
// (2006); Guenole et al., Comput. Mater. Sci. 175, 109584 (2020): semi-implicit Euler, mixing
// after the velocity update, half a step back on uphill motion) over positions and
// orientations, in a fixed box (its Lees-Edwards offset is kept).
//
// Generalised coordinates q_i = (x_i, y_i, l_i theta_i) with l_i = kRotationScale sqrt(I_i), a
// multiple of the particle's radius of gyration (I per unit area, Eq. 72), so that every
// coordinate is a length (2R_s) and every generalised force (F_x, F_y, tau / l_i) a force
// (k_e / 2R_s): the residual compares like with like and one time step serves both. Unit
// "masses".
#include <csignal>
#include <cstdint>
#include <functional>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

// Rotations are slowed by l_i = 3 sqrt(I_i): with l_i = sqrt(I_i) the orientations of alpha = 4
// rods chatter across the cusp of the energy at parallel side-side contacts and a dilute
// packing (phi = 0.50, N = 256) took ~1e6 iterations per minimisation; with 3 sqrt(I) the first
// 30 steps took 4.8e3 iterations in all (10 sqrt(I): no faster). Disks have no torques.
inline constexpr double kRotationScale = 3.0;

// The energy minimised: the paper's contact law (forces.hpp), or the sum over the tip-to-spine
// terms (endpoint_contact.hpp), whose forces are continuous at parallel side-side contacts.
enum class MinimiserLaw { Paper, Endpoints };

// dt_max for the endpoint law (jam sets it): its contacts are up to four terms stiff, and
// with dt_max = 0.5 FIRE chatters on them near jamming (measured on an alpha = 1, N = 64 packing
// decompressed by 3e-5 from a jammed minimum: unconverged after 3e6 iterations, the energy
// creeping down; 2.8e5 / 8.6e4 / 5.8e4 iterations to 1e-13 with dt_max = 0.1 / 0.2 / 0.3, and
// 5.8e4 / 4.6e4 / > 1.2e6 re-minimising it compressed by 2e-5 with 0.2 / 0.3 / 0.5). 0.2 keeps
// a margin from the edge.
inline constexpr double kEndpointDtMax = 0.2;

// The minimiser's state at the top of an iteration, before its force evaluation: with the
// particles of that moment it determines the rest of the minimisation exactly. (The forces do
// not depend on when the neighbour list was built: its rows are sorted and a listed pair out
// of contact adds exact zeros, so a resumed minimisation with a fresh list has the same bits.)
struct FireProgress {
  std::int64_t it = 0;                        // the iteration about to be evaluated
  double dt = 0.0, alpha = 0.0, last_h = 0.0; // time step, mixing, the last move's step
  int n_pos = 0;                              // iterations since the last uphill move
  std::vector<double> vx, vy, vw;             // generalised velocities (2R_s / t0)
};

struct FireParams {
  MinimiserLaw law = MinimiserLaw::Paper;
  // Converged when the largest generalised force on any particle is below force_tol
  // (k_e / 2R_s). An unjammed packing converges too: its overlaps open and the forces decay
  // to zero (a residual force f leaves an energy ~ N f^2, far below any jamming window).
  double force_tol = 1e-13;
  // With force_scale_energy = e > 0 the tolerance scales with the contact forces: converged
  // when the largest generalised force is below force_tol max(1, sqrt(E / (N e))), E the energy
  // (checked every 64 iterations), i.e. the relative accuracy force_tol has at E/N = e. The
  // jamming protocol sets e to its window's top for rods: a packing far above the window only
  // has to be told overcompressed, and near-jammed rod packings creep (quartic modes of a
  // hypostatic packing) — measured, alpha = 4, N = 256 at E/N = 4.5e-11: the residual wandered
  // at 1e-11 - 3e-10 for 4e6 iterations while the energy changed by 1e-4 of itself.
  double force_scale_energy = 0.0;
  // Also converged when the energy per particle (checked every 64 iterations) falls below
  // energy_floor (k_e; 0: never): for the jamming protocol a packing this far below its window
  // is decided unjammed, and the last decades of an unjammed relaxation are the slowest.
  double energy_floor = 0.0;
  // Also converged when the residual with the parallel side-side contacts as line contacts
  // (line_contacts.hpp) is below force_tol, checked every 1024 iterations and at the end (the
  // equilibrium of the model's energy at its cusps; rods only, the paper's law only). max_force
  // then reports it.
  bool line_contacts = false;
  std::int64_t max_iterations = 2'000'000;
  // Time steps (t0 with unit mass). A harmonic contact has stiffness ~ 1/d_ij^2 <= 1, so
  // plain dynamics would need dt < ~0.7; FIRE's restart on uphill motion keeps larger steps
  // safe, and the slow modes of near-jammed packings (floppy clusters, the cusp of the energy
  // at parallel side-side contacts) relax faster with larger steps, but too large ones chatter:
  // a whole N = 256 disk compression (jam.phi_init = 0.7) took 2.6e5, 1.1e5, 4.9e6 iterations
  // with dt_max = 0.2, 0.5, 1.0.
  double dt_start = 0.1, dt_max = 0.5, dt_min = 0.01;
  // No particle moves more than this per iteration (2R_s): large first overlaps of a random
  // start must not push spines through each other.
  double max_move = 0.05;
  int n_delay = 20;
  double f_inc = 1.1, f_dec = 0.5, alpha_start = 0.25, f_alpha = 0.99;
  // Polled every iteration: when non-zero the minimisation returns at once with stopped set
  // (the configuration is then half-minimised; the caller restores its own copy).
  const volatile std::sig_atomic_t* stop = nullptr;
  // Resume a minimisation from this state (p holding its particles) instead of from rest.
  const FireProgress* resume = nullptr;
  // Called with the state at the top of every progress_every-th iteration (not the one a call
  // starts at), and once more, with the state it stops at, when the stop flag ends the
  // minimisation: what a checkpoint in the middle of a long minimisation saves.
  std::function<void(const FireProgress&)> on_progress;
  std::int64_t progress_every = 4096;
};

struct FireResult {
  bool converged = false;
  bool stopped = false;
  std::int64_t iterations = 0;
  double energy = 0.0;    // total elastic energy (k_e)
  double max_force = 0.0; // largest generalised force of the final configuration
  ForceTotals totals;     // pair-loop totals of the final configuration
};

// Minimises the elastic energy of p in box from its current configuration. Positions stay
// wrapped into the box and the neighbour list stays valid (rebuilt as needed, at the box's
// total strain gamma_total). f is scratch sized to p. Throws BlowUp-like std::runtime_error
// if two spines cross.
FireResult fire_minimize(Particles& p, const Box& box, NeighborList& nl, double gamma_total,
                         ForceField& f, const FireParams& par = {});

// Largest generalised force (F_x, F_y, tau / sqrt(I)) over the particles of an evaluation.
double max_generalized_force(const Particles& p, const ForceField& f);

} // namespace shearjam
