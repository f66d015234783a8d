#pragma once
// Heun's move bound: when the predictor of a step may skip its count of the particles over the
// list's threshold, because that count is provably 0. Private to src/.
//
// Under simple shear the count of step n's predicted state (test T', NeighborList::MoveTest) is
// taken right after the corrector of step n - 1 counted the same particles against the test T
// of this step's start (the carried count, Heun::set_carry_count). That corrector also counts,
// per chunk of particles, those not below each level's threshold less a margin m = thresh / 32
// (NeighborList::margin_below). A chunk none of whose particles is, has eps_i(T) < thresh - m
// for all of them. The predictor moves a particle by dt v, v = rate y x + u (u = F/A, the
// non-affine part), and turns it by dt w. Per level, with Delta = dg(T') - dg(T) (the strain
// between the tests), by the triangle inequality on eps_i (neighbor_list.cpp, count_over):
//
//   eps_i(T') <= eps_i(T) + dt |u_i| + dt |rate| |y_i - y_ref,i| + |dt rate - Delta| |y_ref,i|
//                + a_i (dt |w_i| + ||dg(T')| - |dg(T)||)
//
// with |y_i - y_ref,i| <= eps_i(T) < thresh(T) and |y_ref,i| < |y_i| + thresh(T). The
// positions lie in the primary cell, |x_i|, |y_i| < R = Lx + Ly + 1: the bound starts only
// from a completed step (its carried count), and a step's end wraps every particle the
// corrector found outside the cell (Heun::wrap_outside). So if the particle's velocity stays
// within the limits MoveLimits sets (|u| < U, |w| < W, |theta| < Theta), every eps_i(T') is
// below the sum of the right-hand side's bounds, and if that sum plus the round-off of the
// counts (err: far more than the few ulps of coordinates below R that they can lose) is below
// thresh(T'), none is counted: the count is 0 and the predictor may skip it. The same
// decisions, so the same bits.
//
// The bound is on only under simple shear (both tests sheared: lx = ly = 1), for levels the
// carried count covered (a test that counts both levels after one that counted the active one
// alone has no bound), and never at a step whose carried count was not taken or not 0 (the
// list then changed).
#include "heun_loops.hpp"
#include "shearjam/neighbor_list.hpp"

namespace shearjam::detail {

// The margin's fraction of each threshold (m = thresh / 32): a smaller one lets more chunks
// pass the corrector's count, a larger one leaves more room for the predicted move (0.45 m
// each for the non-affine move and the turn). Measured on the bench's disks, the share of
// predictor counts skipped: 91% at N = 1024 with 1/16, 94% with 1/32, 49% with 1/2; 97% at
// 65536 with 1/32 (docs/performance.md, session 28).
inline constexpr double kMoveMargin = 1.0 / 32.0;

struct MoveBound {
  bool on = false;
  MoveLimits lim{};
};

// The predictor's limits for a step whose start was counted against `was` with margins `m`
// (NeighborList::margin_below(was, kMoveMargin)) and whose predicted state is counted against
// `now`; on = false when no bound holds. dt, rate: the predictor's (the first stage's rate);
// amax: the largest spine half-length a_i; Lx, Ly: the box.
MoveBound plan_move_bound(const NeighborList::MoveTest& was, const NeighborList::Margin& m,
                          const NeighborList::MoveTest& now, double dt, double rate, double amax,
                          double Lx, double Ly);

} // namespace shearjam::detail
