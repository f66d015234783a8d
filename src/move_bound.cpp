// Heun's move bound (move_bound.hpp): the limits under which the predictor's count is 0.
#include "move_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shearjam::detail {
namespace {

// One level's fields of a test (the candidates' or the active pairs').
struct Level {
  double lx, ly, dg, thresh;
};
Level candidates(const NeighborList::MoveTest& t) {
  return {t.lx, t.ly, t.dg, t.thresh};
}
Level active(const NeighborList::MoveTest& t) {
  return {t.a_lx, t.a_ly, t.a_dg, t.a_thresh};
}

} // namespace

MoveBound plan_move_bound(const NeighborList::MoveTest& was, const NeighborList::Margin& m,
                          const NeighborList::MoveTest& now, double dt, double rate, double amax,
                          double Lx, double Ly) {
  MoveBound off;
  if (!was.ok || !now.ok || was.active != now.active || was.disks != now.disks) return off;
  // the levels `now` counts, each with the margin the carried count compared against; a level
  // that count did not read (candidates_pass: the active pairs alone) has none
  struct Pair {
    Level was, now;
    double tight;
  } levels[2];
  int k = 0;
  if (!now.active) {
    levels[k++] = {candidates(was), candidates(now), m.thresh};
  } else {
    levels[k++] = {active(was), active(now), m.a_thresh};
    if (!now.candidates_pass) {
      if (was.candidates_pass) return off;
      levels[k++] = {candidates(was), candidates(now), m.thresh};
    }
  }
  constexpr double inf = std::numeric_limits<double>::infinity();
  // The positions lie in the primary cell (a bound starts only from a completed step, whose
  // end wrapped every particle outside it), so |x|, |y| < R; the angles are limited to Theta.
  // That keeps the counts' round-off below err: a few ulps of coordinates below R, of angles
  // below Theta (an angle of 10^4 rad is a strain of about 10^4 of a rod's turning; the bound
  // is then off, not wrong).
  const double R = Lx + Ly + 1.0, Theta = 1.0e4;
  const double err = 1.0e-11 * (1.0 + R) + 1.0e-10 * amax;
  // 0.45 of the smallest margin each for the non-affine move and the turn (0.1 left for the
  // strain's terms and the round-off)
  double share = inf;
  for (int j = 0; j < k; ++j) {
    const Pair& l = levels[j];
    if (l.was.lx != 1.0 || l.was.ly != 1.0 || l.now.lx != 1.0 || l.now.ly != 1.0) return off;
    if (!(l.tight > 0.0)) return off;
    share = std::min(share, 0.45 * (l.was.thresh - l.tight));
  }
  if (!(share > 0.0) || !(dt > 0.0)) return off;
  MoveBound b;
  const double U = share / dt, W = amax > 0.0 ? share / (dt * amax) : inf;
  b.lim = {U * U, W, Theta};
  for (int j = 0; j < k; ++j) {
    const Pair& l = levels[j];
    const double tT = l.was.thresh, delta = l.now.dg - l.was.dg;
    const double turn =
        amax > 0.0 ? share + amax * std::abs(std::abs(l.now.dg) - std::abs(l.was.dg)) : 0.0;
    const double reach = l.tight + dt * std::abs(rate) * tT + share +
                         std::abs(dt * rate - delta) * (R + tT) + turn + err;
    // (U^2 and the sums rounded: 1e-9 of the reach covers them many times over)
    if (!(reach * (1.0 + 1.0e-9) < l.now.thresh)) return off;
  }
  b.on = true;
  return b;
}

} // namespace shearjam::detail
