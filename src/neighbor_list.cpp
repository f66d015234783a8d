#include "shearjam/neighbor_list.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>

#include "shearjam/geometry.hpp"
#include "shearjam/multiversion.hpp"
#include "shearjam/parallel.hpp"
#include "shearjam/species.hpp"
#include "shearjam/trig.hpp"

namespace shearjam {

double NeighborList::range_with(const Particles& p, double skin) const {
  double amax = 0.0, rmax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    amax = std::max(amax, p.a[i]);
    rmax = std::max(rmax, p.R[i]);
  }
  return 2.0 * amax + 2.0 * rmax + skin;
}

namespace {

// How many particles of [b, e) moved by eps_i >= thresh since the build: a plain sum, which
// vectorises (a max reduction does not without -ffinite-math-only). Sheared box (strain dg
// since the build, lx = ly = 1): eps_i = |r_i - r_ref,i - dg y_ref,i x| + a_i (|dtheta_i| + |dg|);
// box scaled by (lx, ly), dg = 0: eps_i = |r_i - Lambda r_ref,i| + a_i |dtheta_i| (the factors
// 1 and the zero change no bit of the sheared case).
// Typed: a_i by type (MoveTest::species), the same values as p.a.
// Tight: also how many are not below tight (< thresh: Heun's move bound, move_bound.hpp), into
// tover; the count itself is the same expression either way.
template <bool Typed, bool Tight>
SHEARJAM_MULTIVERSION std::int64_t
count_over(std::size_t b, std::size_t e, double lx, double ly, double dg, double thresh,
           const Particles& p, const double (&a_of)[2], const double* __restrict xr,
           const double* __restrict yr, const double* __restrict thr, double tight,
           std::int64_t& tover) {
  const double adg = std::abs(dg);
  const double *__restrict x = p.x.data(), *__restrict y = p.y.data(),
               *__restrict th = p.theta.data(), *__restrict pa = p.a.data();
  const ByType<Typed> a(p.type.data(), a_of);
  std::int64_t over = 0, tov = 0;
  for (std::size_t i = b; i < e; ++i) {
    const double dx = x[i] - lx * xr[i] - dg * yr[i];
    const double dy = y[i] - ly * yr[i];
    const double eps = std::sqrt(dx * dx + dy * dy) + a(pa, i) * (std::abs(th[i] - thr[i]) + adg);
    over += !(eps < thresh);
    if constexpr (Tight) tov += !(eps < tight);
  }
  if constexpr (Tight) tover += tov;
  return over;
}

// Disks (a = 0): eps_i = |dr_i|, and sqrt(d^2) < thresh exactly when d^2 < sq_bound
// (sqrt_bound), so the same count without a square root (one per particle and count: 2-3% of
// a disk step at N = 1024). Tight: d^2 against sq_tight.
template <bool Tight>
SHEARJAM_MULTIVERSION std::int64_t
count_over_disks(std::size_t b, std::size_t e, double lx, double ly, double dg, double sq_bound,
                 const Particles& p, const double* __restrict xr, const double* __restrict yr,
                 double sq_tight, std::int64_t& tover) {
  const double *__restrict x = p.x.data(), *__restrict y = p.y.data();
  std::int64_t over = 0, tov = 0;
  for (std::size_t i = b; i < e; ++i) {
    const double dx = x[i] - lx * xr[i] - dg * yr[i];
    const double dy = y[i] - ly * yr[i];
    const double d2 = dx * dx + dy * dy;
    over += !(d2 < sq_bound);
    if constexpr (Tight) tov += !(d2 < sq_tight);
  }
  if constexpr (Tight) tover += tov;
  return over;
}

// Both levels' counts in one pass (two levels): kCandidateUnit x candidates' + active count.
// Each is count_over's (count_over_disks') expression against its own reference state. Tight:
// the particles not below either level's tight threshold.
template <bool Typed, bool Tight>
SHEARJAM_MULTIVERSION std::int64_t
count_over_both(std::size_t b, std::size_t e, const NeighborList::MoveTest& t,
                const Particles& p, const double* __restrict xr, const double* __restrict yr,
                const double* __restrict thr, const double* __restrict xa,
                const double* __restrict ya, const double* __restrict tha,
                const NeighborList::Margin& tt, std::int64_t& tover) {
  const double lx = t.lx, ly = t.ly, dg = t.dg, thresh = t.thresh, adg = std::abs(dg);
  const double alx = t.a_lx, aly = t.a_ly, adg_ = t.a_dg, athresh = t.a_thresh,
               aadg = std::abs(adg_);
  const double tight = tt.thresh, a_tight = tt.a_thresh;
  const double *__restrict x = p.x.data(), *__restrict y = p.y.data(),
               *__restrict th = p.theta.data(), *__restrict pa = p.a.data();
  const ByType<Typed> a(p.type.data(), t.a_of);
  std::int64_t over = 0, over_a = 0, tov = 0;
  for (std::size_t i = b; i < e; ++i) {
    const double ai = a(pa, i);
    const double dx = x[i] - lx * xr[i] - dg * yr[i];
    const double dy = y[i] - ly * yr[i];
    const double eps = std::sqrt(dx * dx + dy * dy) + ai * (std::abs(th[i] - thr[i]) + adg);
    over += !(eps < thresh);
    const double ex = x[i] - alx * xa[i] - adg_ * ya[i];
    const double ey = y[i] - aly * ya[i];
    const double eps_a = std::sqrt(ex * ex + ey * ey) + ai * (std::abs(th[i] - tha[i]) + aadg);
    over_a += !(eps_a < athresh);
    if constexpr (Tight) tov += !(eps < tight) | !(eps_a < a_tight);
  }
  if constexpr (Tight) tover += tov;
  return over * NeighborList::kCandidateUnit + over_a;
}

template <bool Tight>
SHEARJAM_MULTIVERSION std::int64_t
count_over_disks_both(std::size_t b, std::size_t e, const NeighborList::MoveTest& t,
                      const Particles& p, const double* __restrict xr,
                      const double* __restrict yr, const double* __restrict xa,
                      const double* __restrict ya, const NeighborList::Margin& tt,
                      std::int64_t& tover) {
  const double lx = t.lx, ly = t.ly, dg = t.dg, sq = t.sq_bound;
  const double alx = t.a_lx, aly = t.a_ly, adg = t.a_dg, asq = t.a_sq_bound;
  const double sq_tight = tt.sq, a_sq_tight = tt.a_sq;
  const double *__restrict x = p.x.data(), *__restrict y = p.y.data();
  std::int64_t over = 0, over_a = 0, tov = 0;
  for (std::size_t i = b; i < e; ++i) {
    const double dx = x[i] - lx * xr[i] - dg * yr[i];
    const double dy = y[i] - ly * yr[i];
    const double d2 = dx * dx + dy * dy;
    over += !(d2 < sq);
    const double ex = x[i] - alx * xa[i] - adg * ya[i];
    const double ey = y[i] - aly * ya[i];
    const double e2 = ex * ex + ey * ey;
    over_a += !(e2 < asq);
    if constexpr (Tight) tov += !(d2 < sq_tight) | !(e2 < a_sq_tight);
  }
  if constexpr (Tight) tover += tov;
  return over * NeighborList::kCandidateUnit + over_a;
}

// The centres of i and j closer than a_i + a_j + R_i + R_j + skin (nearest image).
bool near_centres(const Particles& p, const Box& box, std::size_t i, std::size_t j,
                  double skin) {
  double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
  box.minimum_image(dx, dy);
  const double reach = p.a[i] + p.a[j] + p.R[i] + p.R[j] + skin;
  return dx * dx + dy * dy < reach * reach;
}

// The listing criterion: the spines of i and j closer than R_i + R_j + skin (near_centres'
// test first). ux, uy: the particles' spine directions.
bool within(const Particles& p, const Box& box, const double* ux, const double* uy,
            std::size_t i, std::size_t j, double skin) {
  double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
  box.minimum_image(dx, dy);
  const double reach = p.a[i] + p.a[j] + p.R[i] + p.R[j] + skin;
  if (dx * dx + dy * dy >= reach * reach) return false;
  const double cut = p.R[i] + p.R[j] + skin;
  const SpineGeometry g = spine_distance({dx, dy}, {ux[i], uy[i]}, p.a[i], {ux[j], uy[j]}, p.a[j]);
  return g.r2 < cut * cut;
}

// The largest eps_i of count_over's formula over [0, n) (NaN if any is: no bound).
double max_moved(const Particles& p, double dg, const double* xr, const double* yr,
                 const double* thr) {
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - xr[i] - dg * yr[i], dy = p.y[i] - yr[i];
    const double eps =
        std::sqrt(dx * dx + dy * dy) + p.a[i] * (std::abs(p.theta[i] - thr[i]) + std::abs(dg));
    if (!(eps <= top)) top = eps; // (NaN stays)
  }
  return top;
}

} // namespace

double sqrt_bound(double t) {
  if (!(t > 0.0)) return 0.0; // sqrt(d^2) >= 0 >= t: every d^2 counts, as !(d^2 < 0) does
  constexpr double inf = std::numeric_limits<double>::infinity();
  // {q : sqrt(q) >= t} is [bound, inf) since sqrt is correctly rounded, hence monotone; t^2
  // lies within a few doubles of its lower end
  double q = t * t;
  if (!(q < inf)) return q; // (t^2 overflows: no finite q has sqrt(q) >= t)
  // the next double towards 0 or towards infinity of a finite q >= 0: its bits minus or plus
  // one, what std::nextafter gives without its call (this runs four times per step)
  const auto down = [](double v) {
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) - 1);
  };
  const auto up = [](double v) {
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) + 1);
  };
  // Nearly always the bound is t^2 or one of its neighbours: three independent square roots
  // (no chain of them), then the search below only if none of the three decides.
  if (q > 0.0) {
    const double below = down(q), above = up(q);
    const bool b = std::sqrt(below) >= t, at = std::sqrt(q) >= t, a = std::sqrt(above) >= t;
    if (!b && at) return q;
    if (!b && !at && a) return above;
    q = b ? below : above;
  }
  while (q > 0.0 && std::sqrt(q) >= t) q = down(q);
  while (std::sqrt(q) < t) q = up(q);
  return q;
}

void NeighborList::level_test(const Particles& p, const Box& box, double gamma_total,
                              const Level& l, bool& ok, double& lx, double& ly, double& dg,
                              double& thresh, double& sq_bound) const {
  const Reference& r = l.ref;
  if (box.Lx == r.Lx && box.Ly == r.Ly) {
    lx = ly = 1.0;
    dg = gamma_total - r.gamma;
    // Valid when 2 max_i eps_i + |dgamma| (dmax + skin) < skin, i.e. every eps_i below the
    // threshold.
    thresh = 0.5 * (l.skin - std::abs(dg) * (dmax_ + l.skin));
  } else {
    lx = box.Lx / r.Lx, ly = box.Ly / r.Ly, dg = 0.0;
    const double shrink =
        lx == ly ? std::max(0.0, 1.0 - lx) : std::max(std::abs(lx - 1.0), std::abs(ly - 1.0));
    // constant for the particles: once per build
    if (!(r.range > 0.0)) r.range = range_with(p, l.skin);
    // Valid when shrink range / lambda_min + 2 max_i eps_i < skin, i.e. every eps_i below:
    thresh = 0.5 * (l.skin - shrink * r.range / std::min(lx, ly));
  }
  ok = thresh > 0.0;
  sq_bound = sqrt_bound(thresh);
}

NeighborList::MoveTest NeighborList::move_test(const Particles& p, const Box& box,
                                               double gamma_total) const {
  MoveTest t{false, 1.0, 1.0, 0.0, 0.0};
  if (!built_) return t; // nothing to count against: rebuild
  level_test(p, box, gamma_total, {skin_, cand_}, t.ok, t.lx, t.ly, t.dg, t.thresh,
             t.sq_bound);
  if (!split()) return t;
  bool a_ok = false;
  level_test(p, box, gamma_total, {margin_a_, act_}, a_ok, t.a_lx, t.a_ly, t.a_dg,
             t.a_thresh, t.a_sq_bound);
  t.active = true;
  // mirrored candidates: no active state to count against, so the count fails and filters
  if (!filtered_) t.a_thresh = t.a_sq_bound = 0.0;
  // Both tests sheared (lx = ly = 1): for every particle, by the triangle inequality on the
  // displacement, the turn and the strain since each level's state,
  //   eps_i(candidates) <= eps_i(active) + eps_i(candidates, at the filtering) (1 + |a_dg|)
  // (the last factor: the affine term of the candidates is taken at y_ref, the active's at the
  // y of the filtering, which differ by at most that eps). With every eps_i(active) below
  // a_thresh, no candidate eps_i reaches thresh if the sum below stays under it by more than
  // the round-off of the counts (a few ulps of coordinates below Lx + Ly).
  const double err = 1e-12 * (1.0 + box.Lx + box.Ly);
  t.candidates_pass = filtered_ && a_ok && t.ok && t.lx == 1.0 && t.ly == 1.0 &&
                      t.a_lx == 1.0 && t.a_ly == 1.0 &&
                      t.a_thresh + eps_at_filter_ * (1.0 + std::abs(t.a_dg)) + 4.0 * err <
                          t.thresh;
  return t;
}

template <bool WithMargin>
std::int64_t NeighborList::count_level(const MoveTest& t, const Reference& r, double lx,
                                       double ly, double dg, double thresh, double sq_bound,
                                       const Particles& p, std::size_t b, std::size_t e,
                                       double tight, double sq_tight,
                                       std::int64_t& tover) const {
  // disks: a_i (...) = 0 exactly for finite angles, so the same count without reading them
  if (t.disks)
    return count_over_disks<WithMargin>(b, e, lx, ly, dg, sq_bound, p, r.x.data(), r.y.data(),
                                        sq_tight, tover);
  return t.species ? count_over<true, WithMargin>(b, e, lx, ly, dg, thresh, p, t.a_of,
                                                  r.x.data(), r.y.data(), r.th.data(), tight,
                                                  tover)
                   : count_over<false, WithMargin>(b, e, lx, ly, dg, thresh, p, t.a_of,
                                                   r.x.data(), r.y.data(), r.th.data(), tight,
                                                   tover);
}

template <bool WithMargin>
std::int64_t NeighborList::count_with(const MoveTest& t, const Particles& p, std::size_t b,
                                      std::size_t e, const Margin& m,
                                      std::int64_t& tover) const {
  if (t.active && t.candidates_pass) // the active count alone
    return count_level<WithMargin>(t, act_, t.a_lx, t.a_ly, t.a_dg, t.a_thresh, t.a_sq_bound, p,
                                   b, e, m.a_thresh, m.a_sq, tover);
  if (!t.active) // one level's count
    return count_level<WithMargin>(t, cand_, t.lx, t.ly, t.dg, t.thresh, t.sq_bound, p, b, e,
                                   m.thresh, m.sq, tover);
  const double *xr = cand_.x.data(), *yr = cand_.y.data(), *thr = cand_.th.data();
  const double *xa = act_.x.data(), *ya = act_.y.data(), *tha = act_.th.data();
  if (t.disks) return count_over_disks_both<WithMargin>(b, e, t, p, xr, yr, xa, ya, m, tover);
  return t.species
             ? count_over_both<true, WithMargin>(b, e, t, p, xr, yr, thr, xa, ya, tha, m, tover)
             : count_over_both<false, WithMargin>(b, e, t, p, xr, yr, thr, xa, ya, tha, m, tover);
}

std::int64_t NeighborList::count_moved(const MoveTest& t, const Particles& p, std::size_t b,
                                       std::size_t e) const {
  std::int64_t unused = 0;
  return count_with<false>(t, p, b, e, Margin{}, unused);
}

std::int64_t NeighborList::count_moved(const MoveTest& t, const Particles& p, std::size_t b,
                                       std::size_t e, const Margin& m,
                                       std::int64_t& not_below) const {
  return count_with<true>(t, p, b, e, m, not_below);
}

NeighborList::Margin NeighborList::margin_below(const MoveTest& t, double fraction) {
  // (a threshold <= 0 leaves 0: no particle is below it, as no d^2 is below 0)
  const auto below = [&](double thresh) { return std::max(0.0, thresh * (1.0 - fraction)); };
  Margin m;
  m.thresh = below(t.thresh);
  m.sq = m.thresh * m.thresh;
  m.a_thresh = below(t.a_thresh);
  m.a_sq = m.a_thresh * m.a_thresh;
  return m;
}

bool NeighborList::update(const Particles& p, const Box& box, double gamma_total, bool disks) {
  MoveTest t = move_test(p, box, gamma_total);
  t.disks = disks;
  const std::int64_t moved =
      built_ && t.ok ? count_chunks(p.size(), threads_,
                                    [&](std::size_t b, std::size_t e) {
                                      return count_moved(t, p, b, e);
                                    })
                     : 0;
  return update_counted(p, box, gamma_total, t, moved);
}

std::int64_t NeighborList::count_candidates(const MoveTest& t, const Particles& p) const {
  MoveTest c = t;
  c.active = false;
  return count_chunks(p.size(), threads_,
                      [&](std::size_t b, std::size_t e) { return count_moved(c, p, b, e); });
}

bool NeighborList::update_counted(const Particles& p, const Box& box, double gamma_total,
                                  const MoveTest& t, std::int64_t moved) {
  ++tests_;
  ++build_tests_;
  if (!built_ || !t.ok) {
    build(p, box, gamma_total);
    return true;
  }
  // two levels: moved = kCandidateUnit x candidates' count + active count, each >= 0, or the
  // active count alone (candidates_pass: the candidates' is 0 if that is, else counted here)
  std::int64_t candidates = moved, active = 0;
  if (t.active && t.candidates_pass)
    active = moved, candidates = moved > 0 ? count_candidates(t, p) : 0;
  else if (t.active)
    candidates = moved / kCandidateUnit, active = moved % kCandidateUnit;
  if (candidates != 0) {
    build(p, box, gamma_total);
    return true;
  }
  if (active != 0) refilter(p, box, gamma_total);
  return false;
}

void NeighborList::on_wrap(std::size_t i, double ny, double nx, const Box& box,
                           double gamma_total) {
  // The particle moved by S = (-ny gamma Ly - nx Lx, -ny Ly). Shift the reference by S mapped
  // back through the affine deformation since the build (shear dgamma, box sides L_ref -> L) so
  // the non-affine displacement is unchanged. (For shear, L_ref is the box's L.)
  cand_.wrap(i, ny, nx, box, gamma_total);
  if (filtered_) act_.wrap(i, ny, nx, box, gamma_total);
}

void NeighborList::Reference::wrap(std::size_t i, double ny, double nx, const Box& box,
                                   double gamma_total) {
  const double dg = gamma_total - gamma;
  y[i] -= ny * Ly;
  x[i] += -ny * box.gamma * Ly - nx * Lx + dg * ny * Ly;
}

void NeighborList::Reference::take(const Particles& p, const Box& box, double gamma_total) {
  gamma = gamma_total;
  Lx = box.Lx;
  Ly = box.Ly;
  range = -1.0;
  x = p.x;
  y = p.y;
  th = p.theta;
}

void NeighborList::fill_first() {
  const std::vector<std::int32_t>& st = start();
  const std::size_t n = st.empty() ? 0 : st.size() - 1, np = pairs();
  first_.resize(np);
  for (std::size_t i = 0; i < n; ++i)
    std::fill(first_.begin() + st[i], first_.begin() + st[i + 1], static_cast<std::int32_t>(i));
  new_generation();
}

void NeighborList::new_generation() {
  static std::atomic<std::uint64_t> next{0};
  generation_ = ++next;
}

void NeighborList::build(const Particles& p, const Box& box, double gamma_total) {
  const bool short_life = builds_ > 0 && build_tests_ < kShortLife;
  build_candidates(p, box, gamma_total);
  build_tests_ = 0;
  if (!keep_split_) dormant_ = short_life;
  keep_split_ = false;
  if (split())
    filter(p, box, gamma_total, false);
  else
    fill_first();
}

void NeighborList::refilter(const Particles& p, const Box& box, double gamma_total) {
  ++refilters_;
  // the active level expired after tests_ tests: a wider margin if that was soon
  if (tests_ < kShortLife)
    margin_a_ = std::min(2.0 * margin_a_, 0.5 * skin_);
  else if (tests_ > kLongLife)
    margin_a_ = std::max(0.5 * margin_a_, margin_);
  filter(p, box, gamma_total, true);
  // the candidates' largest eps_i now (sheared: MoveTest::candidates_pass), else no bound
  const bool sheared = box.Lx == cand_.Lx && box.Ly == cand_.Ly;
  eps_at_filter_ = sheared ? max_moved(p, gamma_total - cand_.gamma, cand_.x.data(), cand_.y.data(),
                                       cand_.th.data())
                           : std::numeric_limits<double>::infinity();
}

void NeighborList::filter(const Particles& p, const Box& box, double gamma_total,
                          bool turn_directions) {
  const std::size_t n = p.size();
  const double m = margin_a_;
  filtered_ = true;
  tests_ = 0;
  eps_at_filter_ = 0.0; // (at a build; refilter sets it)
  act_.take(p, box, gamma_total);
  if (turn_directions) { // (at a build: the directions it just took)
    ux_.resize(n);
    uy_.resize(n);
    sin_cos_array(p.theta.data(), uy_.data(), ux_.data(), n);
  }
  // On the list's threads: which candidates stay and how many per particle, their offsets
  // (serial prefix sum), then the pairs written at them (the same list for any count).
  const std::int32_t *st = start_.data(), *nb = nbr_.data();
  keep_.resize(nbr_.size());
  start_a_.assign(n + 1, 0);
  std::uint8_t* keep = keep_.data();
  std::int32_t* count = start_a_.data() + 1;
  const double *ux = ux_.data(), *uy = uy_.data(), *a = p.a.data();
  for_chunks(n, threads_, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      std::int32_t c = 0;
      for (std::int32_t k = st[i]; k < st[i + 1]; ++k) {
        const auto j = static_cast<std::size_t>(nb[k]);
        // disks: the centres' test of within() alone, since their spines are points
        const bool in = a[i] == 0.0 && a[j] == 0.0 ? near_centres(p, box, i, j, m)
                                                   : within(p, box, ux, uy, i, j, m);
        keep[k] = in;
        c += in;
      }
      count[i] = c;
    }
  });
  for (std::size_t i = 0; i < n; ++i) start_a_[i + 1] += start_a_[i];
  nbr_a_.resize(static_cast<std::size_t>(start_a_[n]));
  first_.resize(nbr_a_.size());
  std::int32_t *out = nbr_a_.data(), *first = first_.data();
  const std::int32_t* at = start_a_.data();
  for_chunks(n, threads_, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      for (std::int32_t k = st[i], q = at[i]; k < st[i + 1]; ++k)
        if (keep[k]) out[q] = nb[k], first[q++] = static_cast<std::int32_t>(i);
  });
  new_generation();
}

void NeighborList::mirror_candidates() {
  filtered_ = false;
  dormant_ = false;
  if (two_level()) {
    start_a_ = start_;
    nbr_a_ = nbr_;
    act_ = cand_; // (counted against, never passing: move_test)
  }
  fill_first();
}

void NeighborList::build_candidates(const Particles& p, const Box& box, double gamma_total) {
  const std::size_t n = p.size();
  built_ = true;
  ++builds_;
  cand_.take(p, box, gamma_total);
  ux_.resize(n);
  uy_.resize(n);
  sin_cos_array(p.theta.data(), uy_.data(), ux_.data(), n);
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, p.R[i]);
  dmax_ = 2.0 * rmax;
  const double rc = list_range(p); // centre-centre candidate range
  start_.assign(n + 1, 0);
  nbr_.clear();

  auto consider = [&](std::size_t i, std::size_t j) {
    return within(p, box, ux_.data(), uy_.data(), i, j, skin_);
  };

  // Cells in sheared coordinates (sx = x - gamma y): a pair within rc has |dsy| <= rc and
  // |dsx| <= rc sqrt(1 + gamma^2), so 3x3 cells of at least that size cover it.
  const double Lx = box.Lx, Ly = box.Ly;
  // Fewer than 3 cells along a side (small boxes, and pure shear's thin box along y): one cell
  // spans that side and the stencil there is that cell alone. The pairs of each particle are
  // sorted, so the list is the same whatever the cells.
  int ncy = static_cast<int>(std::floor(Ly / rc));
  int ncx = static_cast<int>(std::floor(Lx / (rc * std::sqrt(1.0 + box.gamma * box.gamma))));
  if (ncx < 3 && ncy < 3) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j)
        if (consider(i, j)) nbr_.push_back(static_cast<std::int32_t>(j));
      start_[i + 1] = static_cast<std::int32_t>(nbr_.size());
    }
    return;
  }
  const int reach_y = ncy < 3 ? 0 : 1, reach_x = ncx < 3 ? 0 : 1;
  if (ncy < 3) ncy = 1;
  if (ncx < 3) ncx = 1;
  const std::size_t ncell = static_cast<std::size_t>(ncx) * static_cast<std::size_t>(ncy);
  cell_head_.assign(ncell, -1);
  cell_next_.assign(n, -1);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double sy = p.y[i] - std::floor(p.y[i] / Ly) * Ly;
    double sx = p.x[i] - box.gamma * p.y[i];
    sx -= std::floor(sx / Lx) * Lx;
    int cx = std::min(static_cast<int>(sx / Lx * ncx), ncx - 1);
    int cy = std::min(static_cast<int>(sy / Ly * ncy), ncy - 1);
    const auto c = static_cast<std::int32_t>(cy * ncx + cx);
    cell_of_[i] = c;
    cell_next_[i] = cell_head_[c];
    cell_head_[c] = static_cast<std::int32_t>(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = cell_of_[i] % ncx, cy = cell_of_[i] / ncx;
    const std::size_t first = nbr_.size();
    for (int oy = -reach_y; oy <= reach_y; ++oy) {
      const int yy = (cy + oy + ncy) % ncy;
      for (int ox = -reach_x; ox <= reach_x; ++ox) {
        const int xx = (cx + ox + ncx) % ncx;
        for (std::int32_t j = cell_head_[yy * ncx + xx]; j >= 0; j = cell_next_[j])
          if (static_cast<std::size_t>(j) > i && consider(i, static_cast<std::size_t>(j)))
            nbr_.push_back(j);
      }
    }
    std::sort(nbr_.begin() + static_cast<std::ptrdiff_t>(first), nbr_.end());
    start_[i + 1] = static_cast<std::int32_t>(nbr_.size());
  }
}

} // namespace shearjam
