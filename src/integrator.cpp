#include "shearjam/integrator.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <fmt/format.h>

#include "heun_loops.hpp"
#include "move_bound.hpp"
#include "shearjam/parallel.hpp"

namespace shearjam {
using namespace detail; // the per-particle loops (heun_loops.hpp)

namespace {
constexpr double kNoBound = std::numeric_limits<double>::infinity(); // (ChunkBound: unknown)
} // namespace

Mobility::Mobility(const Particles& p) : inv_area(p.size()), e(p.size()), species(species_of(p)) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    inv_area[i] = 1.0 / p.area[i];
    e[i] = p.dI[i] / p.I[i];
  }
}

void overdamped_velocities(const Particles& p, const Mobility& m, const ForceField& f, double rate,
                           double* vx, double* vy, double* w, int threads, double pure_rate) {
  for_chunks(p.size(), threads, [&](std::size_t b, std::size_t e) {
    velocities_chunk(p, m, f, rate, pure_rate, b, e, vx + b, vy + b, w + b);
  });
}

Heun::Heun(double dt, const Flow& flow, const Particles& p)
    : dt_(dt), flow_(flow), rate_scale_(flow_rate_scale(flow)), shear_(flow_is_shear(flow)),
      samples_(flow_samples(flow)),
      pure_rate_(std::holds_alternative<PureShear>(flow) ? std::get<PureShear>(flow).rate : 0.0),
      disks_(all_disks(p)), mob_(p) {
  const std::size_t n = p.size();
  f_.resize(n);
  f_.known_disks = disks_ ? 1 : 0; // the shapes are fixed, like mob_
  species_ = mob_.species;
  f_.species = mob_.species;
  if (disks_ && pure_rate_ == 0.0) turned_.assign(n, 0); // (Second::spin: one_sweep's marks)
  if (disks_ && pure_rate_ == 0.0) pending_turns_.reserve(kMaxPendingTurns);
  for (auto* v : {&x0_, &y0_, &th0_, &vx1_, &vy1_, &w1_}) v->assign(n, 0.0);
  outside_.assign((n + kParticleChunk - 1) / kParticleChunk, 0);
  bounds_.assign(outside_.size(), ChunkBound{{kNoBound, kNoBound}});
  far_.assign(outside_.size(), 0);
  far_check_.assign(outside_.size(), 0);
  for (std::size_t i = 0; i < n; ++i) amax_ = std::max(amax_, p.a[i]);
}

void Heun::set_species_tables(bool on) {
  mob_.species = on ? species_ : Species{};
  f_.species = mob_.species;
}

void Heun::own_test(NeighborList::MoveTest& t) const {
  t.disks = disks_;
  t.species = mob_.species.on;
  t.a_of[0] = mob_.species.a[0];
  t.a_of[1] = mob_.species.a[1];
}

void Heun::check_crossed(std::int64_t n) const {
  if (tot_.crossed == 0) return;
  throw BlowUp(fmt::format("spines of particles {} and {} crossed (overlap too large) at step {}, "
                           "strain {:.6f}",
                           tot_.crossed_i, tot_.crossed_j, n, strain_at(n)),
               n, strain_at(n));
}

double Heun::first_setup(Particles& p, Box& box, NeighborList& nl, std::int64_t n, Sample* sample) {
  if (p.size() != mob_.inv_area.size())
    throw std::invalid_argument("Heun: particles differ from those it was built for");
  if (!shear_) {
    if (sample && !samples_)
      throw std::logic_error("Heun: sampling needs a flow with a deviatoric strain rate (not "
                             "isotropic compression)");
    if (!(L0_ > 0.0)) throw std::logic_error("Heun: a deforming box without set_box_length_origin");
    set_box_sides(box, n);
  }
  const double g = box_strain_at(n);
  box.gamma = lees_edwards_offset(g);
  bound_start_.on = false; // (take_count sets it)
  // the move bound's back-off (second_setup): the steps in a row whose bound skipped nothing
  const std::uint64_t skipped = bound_stats_.skipped.load();
  if (bound_tried_) bound_idle_ = skipped > bound_seen_ ? 0 : bound_idle_ + 1;
  bound_seen_ = skipped;
  bound_tried_ = false;
  // this step's corrector counts the margins if the next step may try the bound
  margins_now_ = move_bound_ && p.size() >= kMoveBoundMin &&
                 (bound_idle_ < kBoundIdle || (n + 1) % kBoundRetry == 0);
  // (disks: the count reads no angle, three arrays fewer over N)
  if (!take_count(p, box, nl, g, n)) nl.update(p, box, g, disks_);
  // Under compression and pure shear, in box units the host's affine motion drops out: the
  // velocities are the non-affine ones (pure shear still turns the rods).
  return shear_ ? rate_at(n) : 0.0;
}

void Heun::step(Particles& p, Box& box, NeighborList& nl, std::int64_t n, Sample* sample,
                Sampler* sampler) {
  if (sample != nullptr || !samples_) {
    begin(p, box, nl, n, sample, sampler);
    finish(p, box, nl, n);
    return;
  }
  // begin + finish with the predictor (and its count for the list) in the first evaluation's
  // pass: by blocks each block is predicted as soon as its forces are final, while its data is
  // in cache, with no pass of its own over the particles (element-wise: the same bits)
  const double rate = first_setup(p, box, nl, n, sample);
  Second s = second_setup(p, box, nl, n);
  bound_tried_ = s.bound.on;
  s.skip_counts = s.bound.on;
  // Disks outside pure shear all turn at one rate and their angles enter no force: the angles
  // skip the predictor, and the corrector turns them by h (w1 + w2) from the two rates alone.
  // The same bits as the predictor and corrector on theta (lambda = 1: 1 q = q), without the
  // arrays theta0, w1, w2 (+6% for disks at N = 16384: docs/performance.md, session 16).
  s.spin = disks_ && pure_rate_ == 0.0;
  s.w1 = disk_spin(rate);
  if (one_sweep_ && s.test.ok && uses_blocks(f_, p.size())) {
    std::int64_t moved = 0;
    ++sweeps_;
    if (one_sweep(p, box, nl, n, s, rate, moved)) return;
    ++sweeps_stopped_;
    if (tot_.crossed > 0) clear_turned(); // (the state is lost; the marks must not outlive it)
    check_crossed(n);                     // the first evaluation's blow-up, as below
    second_stage(p, box, nl, n, s, moved);
    return;
  }
  std::atomic<std::int64_t> moved{0};
  compute_forces_then(p, box, nl, f_, tot_, [&](std::size_t b, std::size_t e) {
    const std::int64_t m = first_pass(p, nl, s, rate, b, e);
    if (m > 0) moved.fetch_add(m, std::memory_order_relaxed);
  });
  check_crossed(n);
  second_stage(p, box, nl, n, s, moved.load());
}

std::int64_t Heun::first_pass(Particles& p, const NeighborList& nl, const Second& s, double rate,
                              std::size_t b, std::size_t e) {
  const MoveLimits* lim = s.bound.on ? &s.bound.lim : nullptr;
  const std::size_t far =
      s.spin ? disk_velocities(p, mob_, f_, rate, b, e, vx1_.data() + b, vy1_.data() + b, lim)
             : velocities_chunk(p, mob_, f_, rate, pure_rate_, b, e, vx1_.data() + b,
                                vy1_.data() + b, w1_.data() + b, lim);
  const std::size_t seen =
      check_bound_ && lim ? beyond_limits(p, *lim, s.spin, w1_.data() + b, b, e) : 0;
  if (lim) // (for the corrector: this run's particles within the limits)
    for (std::size_t k = b / kParticleChunk; k * kParticleChunk < e; ++k) {
      far_[k] = far > 0;
      if (check_bound_) far_check_[k] = seen > 0;
    }
  predict_positions(p, s, b, e);
  if (!s.test.ok) return 0;
  // the move bound: every particle within its limits, every chunk's bound grown by the
  // predictor below the threshold, so none is over (move_bound.hpp) and the count is 0 without
  // reading the references (at N = 262,144 they come from memory)
  if (lim && far == 0 && predict_zero(s, b, e)) {
    bound_stats_.skipped.fetch_add(1, std::memory_order_relaxed);
    if (check_bound_ && (seen > 0 || nl.count_moved(s.test, p, b, e) != 0))
      bound_stats_.failures.fetch_add(1, std::memory_order_relaxed);
    return 0;
  }
  return nl.count_moved(s.test, p, b, e);
}

std::size_t Heun::beyond_limits(const Particles& p, const MoveLimits& lim, bool spin,
                               const double* w, std::size_t b, std::size_t e) const {
  // "clearly": by more than a relative 1e-9, far above any rounding apart from the loops' own
  // expressions, so that the check never fails a particle those loops rightly passed
  constexpr double kClear = 1.0 + 1e-9;
  const ForceRows r = f_.rows(b, e);
  std::size_t n = 0;
  for (std::size_t i = b; i < e; ++i) {
    const double u = r.fx[i - b] * mob_.inv_area[i], v = r.fy[i - b] * mob_.inv_area[i];
    bool out = u * u + v * v > lim.u2 * kClear * kClear;
    if (!spin)
      out = out || std::abs(w[i - b]) > lim.w * kClear || std::abs(p.theta[i]) > lim.th * kClear;
    n += out ? 1 : 0;
  }
  return n;
}

bool Heun::beyond_seen(std::size_t c, std::size_t c1, std::size_t seen) const {
  if (seen > 0) return true;
  for (std::size_t k = c / kParticleChunk; k * kParticleChunk < c1; ++k)
    if (far_check_[k] != 0) return true;
  return false;
}

bool Heun::predict_zero(const Second& s, std::size_t b, std::size_t e) const {
  for (std::size_t k = b / kParticleChunk; k * kParticleChunk < e; ++k)
    if (!s.bound.predict_zero(bounds_[k])) return false;
  return true;
}

void Heun::begin(Particles& p, Box& box, NeighborList& nl, std::int64_t n, Sample* sample,
                 Sampler* sampler) {
  flush_turns(p); // (its samples and its predictor read the angles)
  const double rate = first_setup(p, box, nl, n, sample);
  // (compression: the totals always, for the caller's pressure threshold)
  if (sample == nullptr && samples_) { // forces only, the velocities in the same threads
    compute_forces_then(p, box, nl, f_, tot_, [&](std::size_t b, std::size_t e) {
      velocities_chunk(p, mob_, f_, rate, pure_rate_, b, e, vx1_.data() + b, vy1_.data() + b,
                       w1_.data() + b);
    });
    check_crossed(n);
    return;
  }
  compute_forces(p, box, nl, f_, tot_, true, sample && sampler ? sampler->records() : nullptr);
  check_crossed(n);
  overdamped_velocities(p, mob_, f_, rate, vx1_.data(), vy1_.data(), w1_.data(), threads_,
                        pure_rate_);
  if (!sample) return;
  const VelocityGradient G = pure_rate_ != 0.0 ? VelocityGradient::pure_shear(pure_rate_)
                                               : VelocityGradient::simple_shear(rate);
  if (sampler)
    sampler->measure(p, box, tot_, w1_.data(), G, rate_scale_, strain_at(n), *sample);
  else
    measure(p, box, tot_, w1_.data(), G, rate_scale_, strain_at(n), *sample);
}

void Heun::set_box_sides(Box& box, std::int64_t n) const {
  const BoxScale s = flow_box_scale(flow_, n, dt_);
  box.Lx = L0_ * s.x;
  box.Ly = L0_ * s.y;
}

void Heun::sample_only(Particles& p, Box& box, NeighborList& nl, std::int64_t n, Sample& sample,
                       Sampler* sampler) {
  begin(p, box, nl, n, &sample, sampler);
}

namespace {

// Particles per piece of the second stage's pass, whose rates stay in a stack buffer (3 x 4 KB).
constexpr std::size_t kRateScratch = 512;

} // namespace

// A corrector's counts summed over the runs of chunks it is called on, from any number of
// threads at once.
struct Heun::SharedTally {
  std::atomic<std::int64_t> bad{0}, out{0}, over{0};
  void add(const Tally& t) {
    if (t.bad > 0) bad.fetch_add(static_cast<std::int64_t>(t.bad), std::memory_order_relaxed);
    if (t.out > 0) out.fetch_add(static_cast<std::int64_t>(t.out), std::memory_order_relaxed);
    if (t.over > 0) over.fetch_add(t.over, std::memory_order_relaxed);
  }
};

void Heun::wrap_outside(Particles& p, const Box& box, NeighborList& nl, double g,
                        const NeighborList::MoveTest* next, std::int64_t& count) {
  const std::size_t np = p.size();
  const double Lx = box.Lx, Ly = box.Ly;
  for (std::size_t k = 0; k < outside_.size(); ++k) { // (in index order, as over all of them)
    if (outside_[k] == 0) continue;
    outside_[k] = 0;
    for (std::size_t i = k * kParticleChunk; i < std::min(np, (k + 1) * kParticleChunk); ++i) {
      double x = p.x[i], y = p.y[i];
      if (y < 0.0 || y >= Ly || x < 0.0 || x >= Lx) {
        // (the particle and its reference move by the same lattice vector, but in rounded
        // arithmetic, so its term of the carried count is taken again)
        if (next) count -= nl.count_moved(*next, p, i, i + 1);
        bounds_[k] = {{kNoBound, kNoBound}}; // (moved by a lattice vector: counted again)
        const Box::Shift sh = box.wrap(x, y);
        nl.on_wrap(i, sh.ny, sh.nx, box, g);
        p.x[i] = x;
        p.y[i] = y;
        if (next) count += nl.count_moved(*next, p, i, i + 1);
      }
    }
  }
}

bool Heun::take_count(const Particles& p, const Box& box, NeighborList& nl, double g,
                      std::int64_t n) {
  const Carried c = carried_;
  carried_.valid = false;
  if (!c.valid || c.step != n || c.generation != nl.generation()) return false;
  NeighborList::MoveTest t = nl.move_test(p, box, g);
  own_test(t);
  if (!(t == c.test)) return false;
  ++counts_taken_;
  nl.update_counted(p, box, g, t, c.count);
  // (a count > 0 rebuilt or filtered: the margins were counted against the old references)
  if (c.margins && c.count == 0 && nl.generation() == c.generation)
    bound_start_ = {true, c.test};
  return true;
}

void Heun::carry(const NeighborList& nl, std::int64_t n, const NeighborList::MoveTest* next,
                 std::int64_t count) {
  if (next == nullptr) return;
  carried_ = Carried{true, nl.generation(), n + 1, *next, count, margins_now_};
}

Heun::Second Heun::second_setup(const Particles& p, const Box& box, const NeighborList& nl,
                                std::int64_t n) const {
  // shear: the box is fixed; compression and pure shear: its sides change by lambda_x, lambda_y
  // over the step (box units)
  Second s{box, 1.0, 1.0, box_strain_at(n + 1), {}};
  if (!shear_) set_box_sides(s.b1, n + 1);
  if (!shear_) s.lx = s.b1.Lx / box.Lx, s.ly = s.b1.Ly / box.Ly;
  s.b1.gamma = lees_edwards_offset(s.g1);
  // the list's validity test at the predicted state (what nl.update(p, b1, g1) would count in a
  // region of its own)
  s.test = nl.move_test(p, s.b1, s.g1);
  own_test(s.test);
  // (backed off: where the particles move too fast for it, as rods at alpha = 4 and 1 in the
  // bench's states, its checks cost 0.5% of a step for nothing, so after kBoundIdle steps
  // without a skip it is tried only every kBoundRetry-th step until it skips again)
  const bool backed_off = bound_idle_ >= kBoundIdle && n % kBoundRetry != 0;
  if (bound_start_.on && shear_ && pure_rate_ == 0.0 && !backed_off) {
    s.bound = plan_move_bound(bound_start_.test, s.test, dt_, rate_at(n), rate_at(n + 1), amax_,
                              box.Lx, box.Ly);
  }
  return s;
}

void Heun::predict_positions(Particles& p, const Second& s, std::size_t b, std::size_t e) {
  predict_scaled(e - b, dt_, s.lx, p.x.data() + b, x0_.data() + b, vx1_.data() + b);
  predict_scaled(e - b, dt_, s.ly, p.y.data() + b, y0_.data() + b, vy1_.data() + b);
  if (!s.spin) predict_scaled(e - b, dt_, 1.0, p.theta.data() + b, th0_.data() + b, w1_.data() + b);
}

std::int64_t Heun::predict(Particles& p, const NeighborList& nl, const Second& s, std::size_t b,
                           std::size_t e) {
  predict_positions(p, s, b, e);
  return s.test.ok ? nl.count_moved(s.test, p, b, e) : std::int64_t{0};
}

void Heun::finish(Particles& p, Box& box, NeighborList& nl, std::int64_t n) {
  const Second s = second_setup(p, box, nl, n);
  const std::int64_t moved = count_chunks(
      p.size(), threads_, [&](std::size_t b, std::size_t e) { return predict(p, nl, s, b, e); });
  second_stage(p, box, nl, n, s, moved);
}

void Heun::correct(Particles& p, const NeighborList& nl, const Second& s, double rate2, double w2,
                   const NeighborList::MoveTest* next, std::size_t b, std::size_t e, Tally& t,
                   bool skip) const {
  const double h = 0.5 * dt_, lx = s.lx, ly = s.ly;
  const bool margins = next != nullptr && margins_now_;
  const NeighborList::Margin margin =
      margins ? NeighborList::margin_below(*next, kMoveMargin) : NeighborList::Margin{};
  const MoveLimits* lim = skip && margins && s.bound.on ? &s.bound.lim : nullptr;
  for (std::size_t c = b; c < e; c += kRateScratch) {
    // the second stage's rates live only from here to the corrector: in this thread's stack,
    // a few KB that stay in L1, instead of arrays of N that a large system streams through
    // memory (32 B per particle-step for disks, 48 B for rods; docs/performance.md, session 18)
    alignas(64) double v2x[kRateScratch], v2y[kRateScratch], v2w[kRateScratch];
    const std::size_t c1 = std::min(e, c + kRateScratch), m = c1 - c;
    const std::size_t far =
        s.spin ? disk_velocities(p, mob_, f_, rate2, c, c1, v2x, v2y, lim)
               : velocities_chunk(p, mob_, f_, rate2, pure_rate_, c, c1, v2x, v2y, v2w, lim);
    // (check mode: the second stage's, before the corrector moves the angles)
    const bool beyond =
        check_bound_ && lim && beyond_seen(c, c1, beyond_limits(p, *lim, s.spin, v2w, c, c1));
    t.bad += correct_scaled(m, h, lx, p.x.data() + c, x0_.data() + c, vx1_.data() + c, v2x);
    t.bad += correct_scaled(m, h, ly, p.y.data() + c, y0_.data() + c, vy1_.data() + c, v2y);
    if (!s.spin)
      t.bad += correct_scaled(m, h, 1.0, p.theta.data() + c, th0_.data() + c, w1_.data() + c, v2w);
    else if (!defer_turns_) // (deferred: record_turn)
      t.bad += turn_angles(m, h, s.w1, w2, p.theta.data() + c,
                           any_turned_ ? turned_.data() + c : nullptr);
    const std::size_t out = count_outside(m, s.b1.Lx, s.b1.Ly, p.x.data() + c, p.y.data() + c);
    if (out > 0) {
      t.out += out;
      for (std::size_t k = c / kParticleChunk; k <= (c1 - 1) / kParticleChunk; ++k) outside_[k] = 1;
    }
    // the next step's list test, while the corrected particles are in cache
    if (margins)
      t.over += count_with_bound(p, nl, s, *next, margin, c, c1, lim && far == 0, beyond);
    else if (next)
      t.over += nl.count_moved(*next, p, c, c1);
  }
}

std::int64_t Heun::count_with_bound(const Particles& p, const NeighborList& nl, const Second& s,
                                    const NeighborList::MoveTest& next,
                                    const NeighborList::Margin& margin, std::size_t c,
                                    std::size_t c1, bool within, bool beyond) const {
  // (c and c1 are ends of chunks: the passes run on whole chunks)
  const std::size_t k0 = c / kParticleChunk, k1 = (c1 + kParticleChunk - 1) / kParticleChunk;
  bool zero = within; // both stages' velocities within the limits, each chunk's bound grown
  for (std::size_t k = k0; zero && k < k1; ++k)
    zero = far_[k] == 0 && s.bound.correct_zero(bounds_[k]);
  if (zero) { // the count is 0 (move_bound.hpp): the bounds grow instead
    bound_stats_.corrector_skipped.fetch_add(1, std::memory_order_relaxed);
    if (check_bound_ && (beyond || nl.count_moved(next, p, c, c1) != 0))
      bound_stats_.failures.fetch_add(1, std::memory_order_relaxed);
    for (std::size_t k = k0; k < k1; ++k) bounds_[k] = s.bound.grown(bounds_[k]);
    return 0;
  }
  std::int64_t not_below = 0;
  const std::int64_t over = nl.count_moved(next, p, c, c1, margin, not_below);
  const ChunkBound e = counted_bound(next, margin, not_below == 0);
  for (std::size_t k = k0; k < k1; ++k) bounds_[k] = e;
  return over;
}

void Heun::second_stage(Particles& p, Box& box, NeighborList& nl, std::int64_t n, const Second& s,
                        std::int64_t moved) {
  const double g1 = s.g1;
  box.Lx = s.b1.Lx;
  box.Ly = s.b1.Ly;
  box.gamma = s.b1.gamma;
  const std::uint64_t generation = nl.generation(), refilters = nl.refilters();
  nl.update_counted(p, box, g1, s.test, moved);
  // (the move bound's growths hold for the references of the step's start)
  const bool skip =
      s.skip_counts && nl.generation() == generation && nl.refilters() == refilters;
  // the next step's list test (what its first_setup computes for this box and strain), for
  // the corrector to count against
  NeighborList::MoveTest next{};
  const NeighborList::MoveTest* counted = nullptr;
  if (carry_count_) {
    next = nl.move_test(p, box, g1);
    own_test(next);
    if (next.ok) counted = &next;
  }
  // The second evaluation, and in the same threads, as soon as each block's forces are final:
  // the velocities, the corrector, and the counts of non-finite results, of particles that
  // left the primary cell and of those over the list's threshold (exact integer counts, in any
  // order).
  const double rate2 = shear_ ? rate_at(n + 1) : 0.0;
  SharedTally tally;
  const double w2 = disk_spin(rate2);
  compute_forces_then(p, box, nl, f_, tot_, [&](std::size_t b, std::size_t e) {
    Tally t;
    correct(p, nl, s, rate2, w2, counted, b, e, t, skip);
    tally.add(t);
  });
  clear_turned(); // (after a stopped one-sweep step: every angle is turned now)
  record_turn(p, s, w2, n);
  check_crossed(n);
  std::int64_t count = tally.over.load();
  if (tally.out.load() > 0) // the (rare) particles that left the cell
    wrap_outside(p, box, nl, g1, counted, count);
  if (tally.bad.load() > 0) throw_nonfinite(n);
  carry(nl, n, counted, count);
}

void Heun::record_turn(Particles& p, const Second& s, double w2, std::int64_t n) {
  if (!s.spin || !defer_turns_) return;
  if (pending_turns_.size() == kMaxPendingTurns) flush_turns(p);
  pending_turns_.push_back(0.5 * dt_ * (s.w1 + w2)); // correct()'s h (w1 + w2): turn_angles
  pending_step_ = n;
}

void Heun::flush_turns(Particles& p) {
  if (pending_turns_.empty()) return;
  const std::size_t bad =
      apply_turns(p.size(), pending_turns_.data(), pending_turns_.size(), p.theta.data());
  pending_turns_.clear();
  if (bad > 0) throw_nonfinite(pending_step_);
}

void Heun::clear_turned() {
  if (!any_turned_) return;
  std::fill(turned_.begin(), turned_.end(), 0);
  any_turned_ = false;
}

void Heun::throw_nonfinite(std::int64_t n) const {
  throw BlowUp(
      fmt::format("non-finite position or angle after step {}, strain {:.6f}", n, strain_at(n + 1)),
      n, strain_at(n + 1));
}

bool Heun::one_sweep(Particles& p, Box& box, NeighborList& nl, std::int64_t n, const Second& s,
                     double rate, std::int64_t& moved) {
  const double rate2 = shear_ ? rate_at(n + 1) : 0.0, w2 = disk_spin(rate2);
  std::atomic<bool> stop{false};
  std::atomic<std::int64_t> moved_sum{0};
  SharedTally tally;
  // the next step's test is this one: the sweep goes on only while the list stays valid
  const NeighborList::MoveTest* counted = carry_count_ ? &s.test : nullptr;
  // the passes of step() and second_stage(), element-wise (on several threads at once when
  // threads_ > 1)
  const auto first = [&](std::size_t b, std::size_t e) {
    const std::int64_t m = first_pass(p, nl, s, rate, b, e);
    if (m == 0) return;
    moved_sum.fetch_add(m, std::memory_order_relaxed);
    stop.store(true, std::memory_order_relaxed); // the list is rebuilt at the predicted state
  };
  const auto second = [&](std::size_t b, std::size_t e) {
    Tally t;
    correct(p, nl, s, rate2, w2, counted, b, e, t, s.skip_counts);
    tally.add(t);
  };
  // back to the predicted state; the disks' common turn cannot be taken back exactly, but it
  // depends on the two rates alone, so those angles are marked and second_stage skips them
  const auto undo = [&](std::size_t b, std::size_t e) {
    repredict_scaled(e - b, dt_, s.lx, p.x.data() + b, x0_.data() + b, vx1_.data() + b);
    repredict_scaled(e - b, dt_, s.ly, p.y.data() + b, y0_.data() + b, vy1_.data() + b);
    if (!s.spin) {
      repredict_scaled(e - b, dt_, 1.0, p.theta.data() + b, th0_.data() + b, w1_.data() + b);
    } else if (!defer_turns_) { // (deferred: no angle was turned)
      std::fill(turned_.begin() + static_cast<std::ptrdiff_t>(b),
                turned_.begin() + static_cast<std::ptrdiff_t>(e), 1);
      any_turned_ = true;
    }
  };
  ForceTotals tot2;
  const bool done =
      compute_forces_one_sweep(p, box, s.b1, nl, f_, tot_, tot2, {first, second, undo, &stop});
  moved += moved_sum.load();
  if (!done) return false;
  // what second_stage does around its evaluation: the box after the step, the list's decision
  // (valid: no rebuild), the blow-up checks and the wraps
  box.Lx = s.b1.Lx;
  box.Ly = s.b1.Ly;
  box.gamma = s.b1.gamma;
  nl.update_counted(p, box, s.g1, s.test, moved);
  record_turn(p, s, w2, n);
  tot_ = tot2;
  check_crossed(n);
  std::int64_t over = tally.over.load();
  if (tally.out.load() > 0) wrap_outside(p, box, nl, s.g1, counted, over);
  if (tally.bad.load() > 0) throw_nonfinite(n);
  carry(nl, n, counted, over);
  return true;
}

} // namespace shearjam
