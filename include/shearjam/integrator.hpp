#pragma once
// Two-stage Heun integration of the overdamped equations of motion (paper Eq. 18-19) under
// Lees-Edwards shear, or under isotropic compression in box units (flow.hpp). The strain and
// the box side are functions of the integer step count (gamma = n rate dt), never accumulated,
// so they carry no round-off drift and restarts reproduce them exactly.
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/contacts.hpp"
#include "shearjam/flow.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/observables.hpp"
#include "shearjam/particles.hpp"
#include "shearjam/sampler.hpp"

namespace shearjam {

// A run that stopped before its end, at a known step and strain.
class RunStopped : public std::runtime_error {
public:
  RunStopped(const std::string& what, std::int64_t step, double strain)
      : std::runtime_error(what), step_(step), strain_(strain) {}
  std::int64_t step() const { return step_; }
  double strain() const { return strain_; }

private:
  std::int64_t step_;
  double strain_;
};

// Thrown when the state becomes unphysical (NaN/inf, or two spines crossing).
class BlowUp : public RunStopped {
  using RunStopped::RunStopped;
};

// Per-particle constants of the velocity update, derived once from the particles' shapes:
// 1/A_i (units (2R_s)^-2) and e_i = dI_i/I_i (dimensionless), each the same bits as the
// division done at every step would give.
struct Mobility {
  Doubles inv_area, e;
  Species species; // species_of(p): the velocities read 1/A, I and e by type when on
  explicit Mobility(const Particles& p);
};

// Velocities of Eq. 18-19 from the elastic forces: v = rate y x + F/A_i,
// omega = -rate f(theta) + tau/(I_i A_i) (k_d = 1). m must be Mobility(p). Per particle, so
// the same bits on any number of threads.
// With pure_rate != 0: pure shear at eps_dot = pure_rate in box units instead (v = F/A_i,
// omega = -e_i pure_rate sin 2theta + tau/(I_i A_i); rate unused).
void overdamped_velocities(const Particles& p, const Mobility& m, const ForceField& f, double rate,
                           double* vx, double* vy, double* w, int threads = 1,
                           double pure_rate = 0.0);

namespace detail {
// The move bound's limits on a particle about to be predicted (src/move_bound.hpp): its
// non-affine velocity F/A below sqrt(u2), and (rods) |w| below w, |theta| below th.
struct MoveLimits {
  double u2 = 0.0, w = 0.0, th = 0.0;
};
// A chunk's bounds on eps against the carried test, per level (+inf: unknown).
struct ChunkBound {
  double level[2]; // 0: the candidates', 1: the active pairs'
};

struct MoveBound {
  bool on = false;
  MoveLimits lim{};
  // per level (0: the candidates', 1: the active pairs'): whether the counts read it, how much
  // eps grows over the predictor and over the whole step within the limits, and what the bound
  // must stay below to skip the predictor's count (the threshold) and the corrector's (room
  // for the next predictor below it)
  bool reads[2] = {false, false};
  double predict_growth[2] = {0.0, 0.0}, step_growth[2] = {0.0, 0.0};
  double predict_below[2] = {0.0, 0.0}, correct_below[2] = {0.0, 0.0};
  // the chunk's count provably 0 at the predicted state / after the step
  bool predict_zero(const ChunkBound& e) const;
  bool correct_zero(const ChunkBound& e) const;
  // its bounds grown by the step (the corrector skipped its count)
  ChunkBound grown(const ChunkBound& e) const;
};
} // namespace detail

class Heun {
public:
  // dt > 0 and rate (units of t0) for these particles, whose shapes stay fixed: steady shear.
  Heun(double dt, double rate, const Particles& p) : Heun(dt, Flow{SteadyShear{rate}}, p) {}
  // Any flow (flow.hpp): the first stage of step n sees flow_rate(n), the second flow_rate(n+1).
  Heun(double dt, const Flow& flow, const Particles& p);

  // Advances from step n to n + 1. If sample is non-null, the first stage (the configuration at
  // step n, before the step) goes to the sampler, which fills it; without a sampler only the
  // stress, energy and order parameters are measured, no contact statistics. Throws BlowUp.
  // Sampling needs a flow with a deviatoric strain rate (not isotropic compression).
  // Without a sample (and under a flow that samples), the predictor runs in the first
  // evaluation's per-particle pass, beside the velocities: the same bits as begin + finish.
  void step(Particles& p, Box& box, NeighborList& nl, std::int64_t n, Sample* sample,
            Sampler* sampler = nullptr);
  // The two halves of step(): begin() evaluates the configuration at step n (forces, totals(),
  // the first-stage velocities; under compression the totals always, so that a caller can stop
  // at the configuration where the pressure first passes a threshold), finish() completes the
  // step to n + 1 and must follow begin(n) with the particles untouched.
  void begin(Particles& p, Box& box, NeighborList& nl, std::int64_t n, Sample* sample = nullptr,
             Sampler* sampler = nullptr);
  void finish(Particles& p, Box& box, NeighborList& nl, std::int64_t n);

  // Evaluates observables of the current configuration (step n) without advancing.
  void sample_only(Particles& p, Box& box, NeighborList& nl, std::int64_t n, Sample& sample,
                   Sampler* sampler = nullptr);

  // Strain of this run after n steps (what the time series reports).
  double strain_at(std::int64_t n) const { return flow_strain(flow_, n, dt_); }
  // Host shear rate at step n.
  double rate_at(std::int64_t n) const { return flow_rate(flow_, n, dt_); }
  // Total Lees-Edwards strain of the box after n steps: the run's strain plus the offset of a
  // configuration the run started from (0 for a random start). Sets box.gamma and the
  // neighbour-list bookkeeping.
  double box_strain_at(std::int64_t n) const { return gamma0_ + flow_shear_strain(flow_, n, dt_); }
  void set_box_strain_origin(double gamma0) { gamma0_ = gamma0; }
  double box_strain_origin() const { return gamma0_; }
  // Side of the (square) box at step 0, needed by flows that deform the box, and the sides after
  // n steps (set_box_sides: Lx, Ly of box).
  void set_box_length_origin(double L0) { L0_ = L0; }
  double box_length_origin() const { return L0_; }
  double box_length_at(std::int64_t n) const { return L0_ * flow_box_scale(flow_, n, dt_).x; }
  void set_box_sides(Box& box, std::int64_t n) const;
  double dt() const { return dt_; }
  // Threads of the step (>= 1; the results do not depend on it, parallel.hpp).
  void set_threads(int t) {
    threads_ = t < 1 ? 1 : t;
    f_.threads = threads_;
  }
  int threads() const { return threads_; }
  // Whether step() may run both evaluations in one sweep (by blocks, compute_forces_one_sweep:
  // on one thread a sweep, on several one parallel region; on by default). The same bits either
  // way; off for comparisons.
  void set_one_sweep(bool on) { one_sweep_ = on; }
  // Whether such a sweep keeps each block's forces in in-flight scratch (ForceField::ring) rather
  // than in the arrays of N (on by default). The same bits either way; off for comparisons.
  void set_force_ring(bool on) { f_.ring = on; }
  // Disks under shear (unsampled steps) all turn by the same h (w1 + w2) per step, and their
  // angles enter no force. With deferred turns, such a step records its turn instead of
  // applying it, and flush_turns applies the recorded turns to every angle in order: the same
  // additions, the same bits, with one pass over the angles per flush instead of one per step
  // (4% of a disk step at N = 262,144). Meanwhile p.theta lags: only a caller that reads no
  // angle until it flushes may defer (System::advance_unsampled). Turning it off flushes. A
  // non-finite angle (not possible from finite ones) is reported at the flush.
  void defer_turns(Particles& p, bool on) {
    defer_turns_ = on;
    if (!on) flush_turns(p);
  }
  void flush_turns(Particles& p);
  std::size_t turns_pending() const { return pending_turns_.size(); }
  // Whether the per-particle passes read the particles' constants by type (species.hpp) when
  // the particles allow it (on by default). The same bits either way; off for comparisons.
  void set_species_tables(bool on);
  // Whether the corrector also counts the particles over the list's threshold at the state
  // after the step, so that the next step's list test takes that count instead of a pass of
  // its own (the same decision to the bit: the count is exact, against the same references).
  // The count is kept only for the next step, the same list (NeighborList::generation) and
  // the same test. Only for a caller that changes no particle or box between steps without
  // invalidating the list or calling forget_count(): shearjam run's loop (run.cpp) and the
  // benchmarks turn it on, and System::reorder forgets it. Off by default.
  void set_carry_count(bool on) {
    carry_count_ = on;
    carried_.valid = false;
  }
  void forget_count() { carried_.valid = false; }
  // Steps whose list test took the carried count, and the count carried to step n (-1: none).
  std::uint64_t counts_taken() const { return counts_taken_; }
  std::int64_t carried_count(std::int64_t n) const {
    return carried_.valid && carried_.step == n ? carried_.count : -1;
  }
  // The move bound (src/move_bound.hpp): runs of chunks whose predictor skipped its count of
  // the particles over the list's threshold, because the chunks' bounds proved it 0. With check
  // on, each skipped count (the corrector's too) is taken anyway, and bound_failures() counts
  // those that were not 0 (tests: a wrong bound shows there instead of as a missed rebuild),
  // and those skipped with a particle beyond the limits, recomputed from the forces apart from
  // the velocity loops' own checks (a count the bound's slack kept at 0 still shows there).
  std::uint64_t counts_skipped() const { return bound_stats_.skipped.load(); }
  // The same for the corrector's counts (per run of up to 512 particles).
  std::uint64_t corrector_counts_skipped() const { return bound_stats_.corrector_skipped.load(); }
  std::uint64_t bound_failures() const { return bound_stats_.failures.load(); }
  void set_check_move_bound(bool on) { check_bound_ = on; }
  // Off: the predictor and the corrector always count (the same bits; for tests and
  // measurements).
  void set_move_bound(bool on) { move_bound_ = on; }
  // Steps begun in one sweep, and those of them stopped before the second evaluation was done
  // (a list rebuild at the predicted state, or a blow-up), which went on as two evaluations.
  std::uint64_t sweeps() const { return sweeps_; }
  std::uint64_t sweeps_stopped() const { return sweeps_stopped_; }
  // Blocks of the evaluations by blocks (ForceField::parallel_min, block_particles): tests use
  // small ones to have many blocks in a small system. The bits depend on them.
  void set_blocks(std::size_t parallel_min, std::size_t block_particles) {
    f_.parallel_min = parallel_min;
    f_.block_particles = block_particles;
  }
  const Flow& flow() const { return flow_; }
  const ForceField& forces() const { return f_; }
  const ForceTotals& totals() const { return tot_; }

private:
  // What the predictor and the second stage of step n need: the box after the step, its
  // change over the step (box units), and the list's validity test at the predicted state.
  // spin: the disks' angles skip the predictor and turn at w1 then the second stage's rate
  // (step() only; the angles do not enter a disk's forces).
  struct Second {
    Box b1;
    double lx, ly, g1;
    NeighborList::MoveTest test;
    bool spin = false;
    double w1 = 0.0;
    // the limits and growths under which a chunk's counts are 0 (on: the step's start has a
    // bound); skip_counts: step()'s first pass predicted with it, so the corrector may skip too
    detail::MoveBound bound{};
    bool skip_counts = false;
  };
  // What correct() tallies: non-finite results, particles outside the primary cell, and (with
  // a test to count against) particles over the list's threshold.
  struct Tally {
    std::size_t bad = 0, out = 0;
    std::int64_t over = 0;
  };
  struct SharedTally; // Tally from several threads at once (integrator.cpp)
  // The count carried from the corrector of step `step` - 1 (set_carry_count).
  struct Carried {
    bool valid = false;
    std::uint64_t generation = 0;
    std::int64_t step = 0;
    NeighborList::MoveTest test{};
    std::int64_t count = 0;
    bool margins = false; // its corrector also kept bounds_ (margins_now_)
  };
  // The carried count taken at this step's start, 0, the list unchanged: the test the move
  // bound starts from (first_setup).
  struct BoundStart {
    bool on = false;
    NeighborList::MoveTest test{};
  };
  // Counters that passes on several threads add to (copied as values).
  struct BoundStats {
    std::atomic<std::uint64_t> skipped{0}, corrector_skipped{0}, failures{0};
    BoundStats() = default;
    BoundStats(const BoundStats& o) { *this = o; }
    BoundStats& operator=(const BoundStats& o) {
      skipped = o.skipped.load();
      corrector_skipped = o.corrector_skipped.load();
      failures = o.failures.load();
      return *this;
    }
  };
  // The first stage's setup (box sides, offset, list); returns the host shear rate.
  double first_setup(Particles& p, Box& box, NeighborList& nl, std::int64_t n, Sample* sample);
  Second second_setup(const Particles& p, const Box& box, const NeighborList& nl,
                      std::int64_t n) const;
  // The predictor of particles [b, e); returns how many are over the list's threshold.
  std::int64_t predict(Particles& p, const NeighborList& nl, const Second& s, std::size_t b,
                       std::size_t e);
  void predict_positions(Particles& p, const Second& s, std::size_t b, std::size_t e);
  // The move bound proves the predicted state's count of [b, e) 0 (bounds_).
  bool predict_zero(const Second& s, std::size_t b, std::size_t e) const;
  // step()'s pass after the first evaluation: the velocities (for disks that all turn at one
  // rate, without the angles) and the predictor of [b, e); returns predict's count.
  std::int64_t first_pass(Particles& p, const NeighborList& nl, const Second& s, double rate,
                          std::size_t b, std::size_t e);
  // The list update for the predicted state, then the second evaluation and the corrector.
  void second_stage(Particles& p, Box& box, NeighborList& nl, std::int64_t n, const Second& s,
                    std::int64_t moved);
  // The second stage's velocities and corrector of particles [b, e) (for disks that all turn
  // at one rate, the turn, but not of the angles turned_ marks), tallied into t; with `next`,
  // its count of the corrected particles over the list's threshold too.
  // skip: the move bound may skip its count where it proves it 0 (Second::skip_counts, the
  // list unchanged since the predictor).
  void correct(Particles& p, const NeighborList& nl, const Second& s, double rate2, double w2,
               const NeighborList::MoveTest* next, std::size_t b, std::size_t e, Tally& t,
               bool skip) const;
  // The corrector's count of [c, c1) against next, skipped where the move bound proves it 0
  // (within: both stages' velocities of [c, c1) within its limits), else counted with margins;
  // the chunks' bounds kept either way.
  // beyond: check mode saw a particle of [c, c1) beyond the limits (beyond_limits).
  std::int64_t count_with_bound(const Particles& p, const NeighborList& nl, const Second& s,
                                const NeighborList::MoveTest& next,
                                const NeighborList::Margin& margin, std::size_t c,
                                std::size_t c1, bool within, bool beyond) const;
  // Check mode: how many of particles [b, e) are clearly beyond the limits, from the current
  // forces (f_.rows), w[0 .. e - b) (rods) and the angles, in a plain loop of its own.
  std::size_t beyond_limits(const Particles& p, const detail::MoveLimits& lim, bool spin,
                            const double* w, std::size_t b, std::size_t e) const;
  // Check mode: whether chunks [b, e) of the first stage had a particle beyond the limits
  // (far_check_), or those of the second stage (seen).
  bool beyond_seen(std::size_t c, std::size_t c1, std::size_t seen) const;
  // The list test of the next step's first_setup taken from the carried count, if it applies
  // (then true); the count is used up either way.
  bool take_count(const Particles& p, const Box& box, NeighborList& nl, double g, std::int64_t n);
  // The step's corrected count (over particles counted against *next) for step n + 1.
  void carry(const NeighborList& nl, std::int64_t n, const NeighborList::MoveTest* next,
             std::int64_t count);
  // step() with both evaluations in one sweep; false if it could not (left as after the first
  // evaluation: the caller goes on with second_stage).
  bool one_sweep(Particles& p, Box& box, NeighborList& nl, std::int64_t n, const Second& s,
                 double rate, std::int64_t& moved);
  void check_crossed(std::int64_t n) const;
  // A list test of this Heun's particles: disks_ and the species tables it counts with.
  void own_test(NeighborList::MoveTest& t) const;
  [[noreturn]] void throw_nonfinite(std::int64_t n) const;
  void clear_turned(); // unmarks every angle turned_ marks
  // Wraps the particles outside the primary cell into it (the corrector counts them and marks
  // their chunks, outside_, which this scans and unmarks); with `next`, each wrapped particle's
  // term of `count` is taken again after its wrap.
  void wrap_outside(Particles& p, const Box& box, NeighborList& nl, double g,
                    const NeighborList::MoveTest* next, std::int64_t& count);

  double dt_;
  Flow flow_;
  double rate_scale_; // normalises the sampled rotation rate (flow_rate_scale)
  double gamma0_ = 0.0;
  double L0_ = 0.0;  // box side at step 0 (compression)
  bool shear_;       // flow_is_shear(flow_): Lees-Edwards, fixed box
  bool samples_;     // flow_samples(flow_)
  double pure_rate_; // eps_dot of pure shear, else 0
  bool disks_;       // every particle is a disk (alpha = 0), like mob_ fixed at construction
  int threads_ = 1;
  bool one_sweep_ = true;
  std::uint64_t sweeps_ = 0, sweeps_stopped_ = 0;
  bool carry_count_ = false;
  Carried carried_;
  std::uint64_t counts_taken_ = 0;
  // the disks whose common turn a stopped one-sweep step has applied already (any_turned_:
  // some are marked; 1 B per disk, sized at construction for disks outside pure shear)
  std::vector<unsigned char> turned_;
  bool any_turned_ = false;
  // defer_turns: the turns recorded since the last flush (at most kMaxPendingTurns: a step
  // that would exceed it flushes first, so none allocates) and the step of the last one
  static constexpr std::size_t kMaxPendingTurns = 256;
  bool defer_turns_ = false;
  std::vector<double> pending_turns_;
  std::int64_t pending_step_ = 0;
  void record_turn(Particles& p, const Second& s, double w2, std::int64_t n);
  Mobility mob_;
  Species species_; // mob_'s tables as built (set_species_tables turns their use off and on)
  ForceField f_;
  ForceTotals tot_;
  // the state at step n and the first stage's rates (the second stage's live in a stack
  // buffer of its pass: second_stage)
  Doubles x0_, y0_, th0_, vx1_, vy1_, w1_;
  // Per chunk of kParticleChunk particles: the corrector found one outside the primary cell.
  // So wrap_outside reads those chunks, not all N positions (a pass over memory at large N,
  // where some particle leaves the cell in nearly every step). Each chunk is marked only by
  // the thread correcting it (the passes run on whole chunks); a mark left by a one-sweep
  // step's taken-back blocks only widens the scan.
  mutable std::vector<unsigned char> outside_;
  // Per chunk: the move bound's bounds on eps against the carried test (src/move_bound.hpp),
  // kept by the corrector; and whether the predictor found a particle beyond the limits.
  // Written like outside_, by the thread predicting or correcting the chunk.
  mutable std::vector<detail::ChunkBound> bounds_;
  mutable std::vector<unsigned char> far_;
  std::vector<unsigned char> far_check_; // (check mode: beyond_limits of the first stage)
  double amax_ = 0.0; // the largest spine half-length a_i (shapes are fixed)
  bool move_bound_ = true, check_bound_ = false;
  BoundStart bound_start_;
  mutable BoundStats bound_stats_; // (the const corrector counts into it too)
  // its back-off: steps in a row whose bound was on and skipped nothing, the skipped count
  // at the last step's start, and whether that step's bound was on
  static constexpr std::uint32_t kBoundIdle = 16, kBoundRetry = 64;
  // The corrector counts the margins, for the next step's bound, only where the bound pays:
  // in small systems the count it saves reads references in L1 and costs about what its checks
  // do (at N = 256 the bound made disks 2-3% slower; docs/performance.md, session 28).
  // Nor while the bound is backed off, except at the step before each retry.
  static constexpr std::size_t kMoveBoundMin = 1024; // particles
  bool margins_now_ = false; // this step's corrector counts them (first_setup)
  std::uint32_t bound_idle_ = 0;
  std::uint64_t bound_seen_ = 0;
  bool bound_tried_ = false;
};

} // namespace shearjam
