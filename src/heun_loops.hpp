#pragma once
// The per-particle loops of a Heun step (integrator.cpp): the overdamped velocities from the
// forces, the predictor, the corrector and the counts taken in their passes. Free functions
// with raw non-aliasing pointers and counts instead of branches, so that each one vectorises
// (written inside Heun::step, the same loops stayed scalar in its x86-64-v3 clone), each
// compiled for every instruction set of multiversion.hpp with the same bits. Private to src/.
#include <cstddef>

#include "shearjam/drag.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/integrator.hpp"
#include "shearjam/particles.hpp"

namespace shearjam::detail {

// The angular velocity of every disk under simple shear at `rate` (compression: rate 0): for a
// disk the torque is +0 (never written), so tau inv_a / I = +0, and c2 = 0 (ux, uy unset, x 0),
// so f = 0.5 (1 - e 0) = 0.5: w = -rate 0.5 + 0, what the general velocities give, the same
// bits.
inline double disk_spin(double rate) {
  return -rate * drag_f_e(0.0, 0.0) + 0.0;
}

// (MoveLimits: integrator.hpp)
// overdamped_velocities of particles [b, e), into vx[0 .. e - b) (and vy, w): pure shear at
// pure_rate (box units) when it is not 0, else simple shear at `rate`. With lim (simple shear
// only; ignored under pure shear), also how many of them exceed its limits, else 0. The
// velocities are the same bits either way.
std::size_t velocities_chunk(const Particles& p, const Mobility& m, const ForceField& f,
                             double rate, double pure_rate, std::size_t b, std::size_t e,
                             double* vx, double* vy, double* w, const MoveLimits* lim = nullptr);

// Simple shear of disks (f.disks): the translational velocities of velocities_chunk for
// particles [b, e), the same bits, without w (the caller turns the angles itself); lim as
// there.
std::size_t disk_velocities(const Particles& p, const Mobility& m, const ForceField& f,
                            double rate, std::size_t b, std::size_t e, double* vx, double* vy,
                            const MoveLimits* lim = nullptr);

// Predictor q0 = q, q = lambda (q + dt v); corrector q = lambda q0 + h (lambda v1 + v2), h =
// dt/2. lambda = L(n+1)/L(n) is the box's change over the step: Heun for the box coordinate
// s = q / L, ds/dt = v / L, in which the host motion of isotropic compression drops out
// exactly; lambda = 1 (shear, and every angle) is plain Heun, to the bit (1 x = x in IEEE).
// The corrector returns how many results are not finite.
void predict_scaled(std::size_t n, double dt, double lambda, double* q, double* q0,
                    const double* v);
std::size_t correct_scaled(std::size_t n, double h, double lambda, double* q, const double* q0,
                           const double* v1, const double* v2);

// The corrector of angles that all turn at w1, then w2 (disks; never predicted, so q is still
// q0): q = 1 q0 + h (1 w1 + w2) of correct_scaled, the same bits. With done != nullptr, not the
// angles already turned (done[i] != 0: the blocks a stopped one-sweep step corrected,
// Heun::one_sweep), which keep their value. Returns how many are not finite.
std::size_t turn_angles(std::size_t n, double h, double w1, double w2, double* q,
                        const unsigned char* done);

// turn_angles(n, h, w1, w2, q, nullptr) for each of k steps in order, with turns[j] = h (w1 +
// w2) of step j: q[i] = q[i] + turns[j], the same additions in the same order, the same bits
// (Heun::flush_turns). Returns how many results are not finite.
std::size_t apply_turns(std::size_t n, const double* turns, std::size_t k, double* q);

// The predictor again from q0 (q = lambda (q0 + dt v)): the bits predict_scaled gave q, for a
// state whose corrector must be taken back (Heun::one_sweep).
void repredict_scaled(std::size_t n, double dt, double lambda, double* q, const double* q0,
                      const double* v);

// How many of particles [0, n) are outside the primary cell [0, Lx) x [0, Ly).
std::size_t count_outside(std::size_t n, double Lx, double Ly, const double* x, const double* y);

} // namespace shearjam::detail
