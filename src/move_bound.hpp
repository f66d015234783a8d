#pragma once
// Heun's move bound: when the list's counts of the particles over its threshold are provably 0,
// so that the predictor and the corrector may skip them. Private to src/.
//
// Under simple shear every step's counts go against one test T' (NeighborList::MoveTest, at
// the strain after the step): the predictor's, of the predicted state, and the corrector's, of
// the state after the step, which the next step carries as its own test's count
// (Heun::set_carry_count). Heun keeps, per chunk of 256 particles and per level of the list,
// a bound E on eps_i against the carried test T of the step's start (ChunkBound): from an exact
// corrector's count that found every particle below thresh - thresh/32 (NeighborList::
// margin_below), E is that threshold; a corrector that skipped its count grows it by the step's
// growth below; unknown, +inf.
//
// The predictor moves a particle by dt v, v = rate y x + u (u = F/A, the non-affine part), and
// turns it by dt w; with Delta = dg(T') - dg(T) (the strain between the tests), by the triangle
// inequality on eps_i (neighbor_list.cpp, count_over):
//
//   eps_i(T') <= eps_i(T) + dt |u_i| + dt |rate| |y_i - y_ref,i| + |dt rate - Delta| |y_ref,i|
//                + a_i (dt |w_i| + ||dg(T')| - |dg(T)||)
//
// with |y_i - y_ref,i| <= eps_i(T) < thresh(T) (the carried count was 0) and |y_ref,i| < |y_i| +
// thresh(T). The corrector's state x + dt/2 (v1 + v2) grows it by the same terms with the two
// stages' rates (v2 at the predicted y, within dt |u| of y). The positions lie in the primary
// cell, |x_i|, |y_i| < R = Lx + Ly + 1: a bound starts only from a completed step (its carried
// count), and a step's end wraps every particle the corrector found outside the cell
// (Heun::wrap_outside). So while a particle's velocities stay within the limits MoveLimits sets
// (|u| < U, |w| < W, |theta| < Theta) its eps grows by at most the growths below, which include
// the round-off of the counts (err: far more than the few ulps of coordinates below R that they
// can lose). A chunk whose E plus the growth is below the threshold has a count of 0, which is
// skipped: the same decisions, so the same bits. The corrector skips only while E stays room
// for one more predictor below the threshold, then counts again and resets E.
//
// The bound is on only under simple shear (both tests sheared: lx = ly = 1), for levels the
// carried count covered, and never at a step whose carried count was not taken or not 0, or
// after the list changed within the step.
#include "heun_loops.hpp"
#include "shearjam/neighbor_list.hpp"

namespace shearjam::detail {

// The margin's fraction of each threshold (m = thresh / 32): a smaller one lets more chunks
// pass the corrector's count, a larger one leaves more room for the moves. Of it, kMoveShare
// per step each for the non-affine move and the turn: a larger share lets faster particles
// pass the predictor's check, a smaller one lets the corrector skip more steps before it
// counts again (about 1 / kMoveShare - 2). Measured on the bench's disks (docs/performance.md,
// session 28): with the share 0.45 the predictor skipped 94% of its counts at N = 1024 (91%
// with margins of 1/16, 49% with 1/2) and the corrector none; with 0.2 they skip 82% and 55% at
// 1024, 98% and 66% at 65536 and 262,144; with 0.1, none at 65536.
inline constexpr double kMoveMargin = 1.0 / 32.0;
inline constexpr double kMoveShare = 0.2;

// (ChunkBound, MoveBound: integrator.hpp)

// The bound for a step whose start was counted against `was` and whose counts go against
// `now`; on = false when none holds. dt; rate1, rate2: the two stages' host rates; amax: the
// largest spine half-length a_i; Lx, Ly: the box.
MoveBound plan_move_bound(const NeighborList::MoveTest& was, const NeighborList::MoveTest& now,
                          double dt, double rate1, double rate2, double amax, double Lx, double Ly);

// The bounds an exact count with margins m (NeighborList::count_moved) leaves a chunk: each
// read level's margin threshold if no particle was found not below, else +inf.
ChunkBound counted_bound(const NeighborList::MoveTest& t, const NeighborList::Margin& m,
                         bool all_below);

} // namespace shearjam::detail
