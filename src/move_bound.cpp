// Heun's move bound (move_bound.hpp): the limits and growths under which a chunk's count is 0.
#include "move_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shearjam::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One level's fields of a test (the candidates' or the active pairs').
struct Level {
  double lx, ly, dg, thresh;
};
Level level_of(const NeighborList::MoveTest& t, int l) {
  return l == 0 ? Level{t.lx, t.ly, t.dg, t.thresh} : Level{t.a_lx, t.a_ly, t.a_dg, t.a_thresh};
}

// The levels a count against t reads: the candidates' alone (one level), the active pairs'
// alone (candidates_pass) or both.
void levels_read(const NeighborList::MoveTest& t, bool (&reads)[2]) {
  reads[0] = !t.active || !t.candidates_pass;
  reads[1] = t.active;
}

} // namespace

bool MoveBound::predict_zero(const ChunkBound& e) const {
  for (int l = 0; l < 2; ++l)
    if (reads[l] && !(e.level[l] + predict_growth[l] < predict_below[l])) return false;
  return true;
}

bool MoveBound::correct_zero(const ChunkBound& e) const {
  for (int l = 0; l < 2; ++l)
    if (reads[l] && !(e.level[l] + step_growth[l] < correct_below[l])) return false;
  return true;
}

ChunkBound MoveBound::grown(const ChunkBound& e) const {
  ChunkBound g;
  for (int l = 0; l < 2; ++l) g.level[l] = reads[l] ? e.level[l] + step_growth[l] : kInf;
  return g;
}

MoveBound plan_move_bound(const NeighborList::MoveTest& was, const NeighborList::MoveTest& now,
                          double dt, double rate1, double rate2, double amax, double Lx,
                          double Ly) {
  MoveBound off;
  if (!was.ok || !now.ok || was.active != now.active || was.disks != now.disks) return off;
  MoveBound b;
  levels_read(now, b.reads);
  bool had[2];
  levels_read(was, had);
  // The positions lie in the primary cell, so |x|, |y| < R; the angles are limited to Theta.
  // That keeps the counts' round-off below err: a few ulps of coordinates below R, of angles
  // below Theta (an angle of 10^4 rad is a strain of about 10^4 of a rod's turning; the bound
  // is then off, not wrong).
  const double R = Lx + Ly + 1.0, Theta = 1.0e4;
  const double err = 1.0e-11 * (1.0 + R) + 1.0e-10 * amax;
  // kMoveShare of the smallest margin each for the non-affine move and the turn
  double share = kInf;
  for (int l = 0; l < 2; ++l) {
    if (!b.reads[l]) continue;
    const Level w = level_of(was, l), n = level_of(now, l);
    if (!had[l]) return off; // (a level the carried count did not read has no bound)
    if (w.lx != 1.0 || w.ly != 1.0 || n.lx != 1.0 || n.ly != 1.0) return off;
    if (!(n.thresh > 0.0)) return off;
    share = std::min(share, kMoveShare * kMoveMargin * n.thresh);
  }
  if (!(share > 0.0) || !(share < kInf) || !(dt > 0.0)) return off;
  const double U = share / dt, W = amax > 0.0 ? share / (dt * amax) : kInf;
  b.lim = {U * U, W, Theta};
  const double h = 0.5 * dt;
  for (int l = 0; l < 2; ++l) {
    if (!b.reads[l]) continue;
    const Level w = level_of(was, l), n = level_of(now, l);
    const double th = w.thresh, delta = n.dg - w.dg;
    const double turn = amax > 0.0 ? share + amax * std::abs(std::abs(n.dg) - std::abs(w.dg)) : 0.0;
    // (the sums rounded: 1e-9 of each covers them many times over)
    b.predict_growth[l] =
        (share + dt * std::abs(rate1) * th + std::abs(dt * rate1 - delta) * (R + th) + turn + err) *
        (1.0 + 1.0e-9);
    b.step_growth[l] = (share + std::abs(h * (rate1 + rate2) - delta) * (R + th) +
                        h * (std::abs(rate1) + std::abs(rate2)) * (th + share) + turn + err) *
                       (1.0 + 1.0e-9);
    b.predict_below[l] = n.thresh;
    // (room left for the next predictor's growth: a share each for the move and the turn)
    b.correct_below[l] = n.thresh - 2.2 * share;
    if (!(b.predict_growth[l] < kInf) || !(b.step_growth[l] < kInf)) return off;
  }
  b.on = true;
  return b;
}

ChunkBound counted_bound(const NeighborList::MoveTest& t, const NeighborList::Margin& m,
                         bool all_below) {
  bool reads[2];
  levels_read(t, reads);
  ChunkBound e{{kInf, kInf}};
  if (!all_below) return e;
  if (reads[0]) e.level[0] = m.thresh;
  if (reads[1]) e.level[1] = m.a_thresh;
  return e;
}

} // namespace shearjam::detail
