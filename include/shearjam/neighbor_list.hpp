#pragma once
// Verlet list of spine pairs for sheared periodic systems, built with a cell list in the
// box's sheared (Lees-Edwards) coordinates. A pair (i < j) is listed when its spine-spine
// distance at build time is below d_ij + skin. The list stays valid while
//   2 max_i eps_i + |dgamma| (d_max + skin) < skin,
//   eps_i = |non-affine displacement of the centre| + a_i (|dtheta_i| + |dgamma|),
// where dgamma is the strain since the build: every spine point of i is then within eps_i of
// where the affine shear would have carried it, and affine shear shrinks a distance D by at
// most |dgamma| D. So no pair outside the list can come into contact before a rebuild.
// A box whose sides changed since the build by lambda_x = Lx / Lx_ref, lambda_y = Ly / Ly_ref
// (isotropic compression, pure shear; no Lees-Edwards strain) uses
//   shrink range / lambda_min + 2 max_i eps_i < skin,
//   eps_i = |r_i - Lambda r_ref,i| + a_i |dtheta_i|,  Lambda = diag(lambda_x, lambda_y):
// a pair's centre separation changed by at most shrink |D_ref| + |delta_i| + |delta_j|, with
// shrink = max(0, 1 - lambda) when lambda_x = lambda_y = lambda (a uniform expansion never
// brings two spines closer: the spine distance is a distance to a convex set holding 0) and
// max(|lambda_x - 1|, |lambda_y - 1|) otherwise; a pair that can touch now had
// |D_ref| <= range / lambda_min, and the spines turned by a_i |dtheta_i|.
//
// Two levels (margin > 0): the pairs above, the candidates, and among them the active pairs, those
// whose distance was below d_ij + margin when they were last filtered from the candidates. The
// forces read the active pairs only (start, nbr, first, pairs). The same argument with margin for
// skin and the displacements since the filtering keeps every candidate that is not active out of
// contact, so both tests are made at every evaluation (in one count, or the active one alone while
// a bound shows the candidates' to pass with it: MoveTest::candidates_pass); a failed candidate
// test rebuilds both levels (at the same steps as one level would: the pair order, and so every
// sum, is that of the candidates), a failed active test filters again (O(pairs), no cells). A pair
// out of contact adds exact zeros to every sum (a sum that starts at +0 never becomes -0, and x +
// (+-0) = x), so the forces, the stress and the contacts have the same bits with either level: the
// margin changes the speed alone.
#include <cstdint>
#include <utility>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

// The smallest double q >= 0 with sqrt(q) >= t, for t > 0 (0 otherwise): for every d2,
// sqrt(d2) < t exactly when d2 < q.
double sqrt_bound(double t);

class NeighborList {
public:
  // skin > 0, units of 2R_s; margin: the active level's, 0 (one level) or in (0, skin).
  explicit NeighborList(double skin = 0.4, double margin = 0.0)
      : skin_(skin), margin_(margin > 0.0 && margin < skin ? margin : 0.0), margin_a_(margin_) {}

  // Rebuilds the list for the current state (O(N) with cells; a side too short for 3 cells is
  // one row of cells; O(N^2) only for boxes too small for 3 cells along either side). The box must
  // be at its current Lees-Edwards offset.
  void build(const Particles& p, const Box& box, double gamma_total);

  // Shift the stored reference position of particle i by the same lattice vector the caller
  // applied to the particle when wrapping it into the box (ny rows in y, nx periods in x).
  void on_wrap(std::size_t i, double ny, double nx, const Box& box, double gamma_total);

  // Ensures validity, rebuilding if needed; returns true if it rebuilt. disks: the caller
  // knows every particle is a disk, so the count reads no angle (MoveTest::disks below; the same
  // decision).
  // (Two levels: a failed active test alone filters again and returns false.)
  bool update(const Particles& p, const Box& box, double gamma_total, bool disks = false);

  // update() in two halves, so that a caller can count inside a pass of its own (Heun's
  // predictor) instead of in a loop of the list's: move_test gives the test update() applies
  // for (box, gamma_total) - the sheared test if the box has the sides of the build, else the
  // scaled one; ok = false when the affine change alone uses up the skin -, count_moved
  // counts the particles of [b, e) over its threshold, and update_counted rebuilds when the
  // list was not built, the test is not ok, or any particle was counted. The same decisions
  // as update(), to the bit.
  // disks: set by a caller that knows every particle is a disk (a = 0), whose angles then drop
  // out of the count exactly (0 times a finite change is 0), so it reads no angle: the same
  // count with three arrays fewer.
  struct MoveTest {
    bool ok;
    double lx, ly, dg, thresh;
    // the smallest d^2 >= 0 with sqrt(d^2) >= thresh (sqrt_bound): the disks' count compares
    // d^2 with it, without a square root, and decides exactly as sqrt(d^2) < thresh would
    double sq_bound = 0.0;
    // two levels: the active pairs' test (the same fields against the state of the last
    // filtering); the count is then kCandidateUnit x (candidates' count) + active count
    bool active = false;
    double a_lx = 1.0, a_ly = 1.0, a_dg = 0.0, a_thresh = 0.0, a_sq_bound = 0.0;
    // the candidates' count is 0 whenever the active count is (a bound from the last
    // filtering: refilter), so only the active count is taken, and returned alone
    bool candidates_pass = false;
    bool disks = false;
    // with species: the spine half-lengths by Particles::type (Species::a), read instead of
    // p.a (the same values, so the same count)
    bool species = false;
    double a_of[2] = {0.0, 0.0};
    bool operator==(const MoveTest&) const = default; // the same test, field for field
  };
  MoveTest move_test(const Particles& p, const Box& box, double gamma_total) const;
  std::int64_t count_moved(const MoveTest& t, const Particles& p, std::size_t b,
                           std::size_t e) const;
  // Thresholds a fraction below each level's of a test (Heun's move bound, move_bound.hpp),
  // compared as the count compares: eps < thresh (rods), d^2 < sq (disks); a_*: the active
  // level's.
  struct Margin {
    double thresh = 0.0, sq = 0.0, a_thresh = 0.0, a_sq = 0.0;
  };
  static Margin margin_below(const MoveTest& t, double fraction);
  // count_moved, and in the same pass how many of [b, e) are not below m in some level that
  // count reads, added to not_below. The count is the same expression, the same bits.
  std::int64_t count_moved(const MoveTest& t, const Particles& p, std::size_t b, std::size_t e,
                           const Margin& m, std::int64_t& not_below) const;
  bool update_counted(const Particles& p, const Box& box, double gamma_total, const MoveTest& t,
                      std::int64_t moved);

  // Two levels: count_moved's unit of the candidates' count (the active count below it: fewer
  // than 2^32 particles). Sums and differences of counts keep both parts.
  static constexpr std::int64_t kCandidateUnit = std::int64_t{1} << 32;

  // CSR half list of the pairs the forces read (two levels: the active ones): neighbours of i
  // are nbr()[start()[i] .. start()[i+1]), all j > i, in increasing order.
  const std::vector<std::int32_t>& start() const { return split() ? start_a_ : start_; }
  const std::vector<std::int32_t>& nbr() const { return split() ? nbr_a_ : nbr_; }
  // The same pairs as a flat list: pair k is (first()[k], nbr()[k]), in the CSR order.
  const std::vector<std::int32_t>& first() const { return first_; }
  std::size_t pairs() const { return nbr().size(); }
  // The candidates (one level: the same pairs).
  std::size_t candidate_pairs() const { return nbr_.size(); }
  bool two_level() const { return margin_ > 0.0; }
  // Two levels in use now: not while the candidates themselves last fewer than kShortLife
  // tests (a random start, a fast deformation), when a filtering per build would cost more than
  // the pairs it leaves out; from a build after a longer life on, they are split again.
  bool split() const { return two_level() && !dormant_; }
  // The margin of the active pairs now. It adapts to how fast they expire (at each refilter):
  // from the constructor's, doubled after an active level that lasted fewer than kShortLife tests,
  // up to skin / 2, and halved back after one that lasted more than kLongLife. A filtering
  // costs about as much as a few evaluations, so fast motion (a random start, high rates) must
  // not filter every few steps. Speed alone: no bit depends on it.
  double margin() const { return margin_a_; }
  static constexpr std::uint64_t kShortLife = 100, kLongLife = 800;
  // Filterings of the active pairs since construction, rebuilds excluded (not checkpointed).
  std::uint64_t refilters() const { return refilters_; }
  // Identifies the list's current contents, unique in the process (a new value at every build
  // and restore; a copy keeps it): what derived views of the list (block_split.hpp) key on.
  std::uint64_t generation() const { return generation_; }
  std::uint64_t builds() const { return builds_; }
  double skin() const { return skin_; }
  // Threads for update() and build() (the list and every decision are the same for any count).
  void set_threads(int t) { threads_ = t < 1 ? 1 : t; }
  // Largest centre-centre distance at which two particles can be listed (two levels: be
  // candidates).
  double list_range(const Particles& p) const { return range_with(p, skin_); }
  // The next update rebuilds (a renumbering): in the levels in use now, since that build says
  // nothing of how fast the candidates expire.
  void invalidate() {
    built_ = false;
    keep_split_ = true;
  }

  // Everything that decides future rebuilds and the pair order, for exact checkpoints.
  struct State {
    bool built = false;
    std::uint64_t builds = 0;
    double gamma_ref = 0.0, dmax = 0.0;
    Doubles xr, yr, thr;
    std::vector<std::int32_t> start, nbr;
    double Lx_ref = 0.0, Ly_ref = 0.0; // box sides at the build
  };
  State state() const {
    return {built_,  builds_, cand_.gamma, dmax_,    cand_.x,
            cand_.y, cand_.th, start_,     nbr_,     cand_.Lx, cand_.Ly};
  }
  // Restores a saved state (the candidates; the active pairs are filtered again at the next
  // test, which no bit depends on); the particle count must match the arrays.
  void restore(State s) {
    built_ = s.built;
    builds_ = s.builds;
    cand_.gamma = s.gamma_ref;
    dmax_ = s.dmax;
    cand_.x = std::move(s.xr);
    cand_.y = std::move(s.yr);
    cand_.th = std::move(s.thr);
    start_ = std::move(s.start);
    nbr_ = std::move(s.nbr);
    cand_.Lx = s.Lx_ref;
    cand_.Ly = s.Ly_ref;
    cand_.range = -1.0;
    mirror_candidates();
  }

private:
  // A level's reference state: the particles, the strain and the box sides when it was built
  // (candidates) or filtered (active pairs), and its range (range_with its skin; cached).
  struct Reference {
    double gamma = 0.0, Lx = 0.0, Ly = 0.0;
    mutable double range = -1.0;
    Doubles x, y, th;
    void take(const Particles& p, const Box& box, double gamma_total);
    // on_wrap's shift of particle i's reference
    void wrap(std::size_t i, double ny, double nx, const Box& box, double gamma_total);
  };
  // One level's test: its skin and reference state.
  struct Level {
    double skin;
    const Reference& ref;
  };
  double range_with(const Particles& p, double skin) const;
  void level_test(const Particles& p, const Box& box, double gamma_total, const Level& l,
                  bool& ok, double& lx, double& ly, double& dg, double& thresh,
                  double& sq_bound) const;

  void fill_first(); // first_ from start() and nbr(); a new generation_
  void new_generation();
  void build_candidates(const Particles& p, const Box& box, double gamma_total);
  // The active pairs: the candidates within d_ij + margin now, and the state they were taken at
  // (refilter: counted in refilters(); filter: turn_directions = false reuses the build's).
  void refilter(const Particles& p, const Box& box, double gamma_total);
  void filter(const Particles& p, const Box& box, double gamma_total, bool turn_directions);
  // One level's count over [b, e) with its test's fields (lx, ly, dg, thresh, sq_bound);
  // WithMargin: also the particles not below (tight, sq_tight), into tover.
  template <bool WithMargin>
  std::int64_t count_level(const MoveTest& t, const Reference& r, double lx, double ly,
                           double dg, double thresh, double sq_bound, const Particles& p,
                           std::size_t b, std::size_t e, double tight, double sq_tight,
                           std::int64_t& tover) const;
  template <bool WithMargin>
  std::int64_t count_with(const MoveTest& t, const Particles& p, std::size_t b, std::size_t e,
                          const Margin& m, std::int64_t& tover) const;
  // The candidates' count alone (one level's), over every particle.
  std::int64_t count_candidates(const MoveTest& t, const Particles& p) const;
  // Until the next filtering, the active pairs are all the candidates (valid with any
  // displacement) and their test always fails.
  void mirror_candidates();

  double skin_;
  int threads_ = 1;
  bool built_ = false;
  std::uint64_t builds_ = 0;
  Reference cand_;      // the candidates' (the one level's)
  double dmax_ = 0.0;   // largest R_i + R_j
  std::vector<std::int32_t> start_, nbr_;
  std::vector<std::int32_t> first_; // derived from start() (not checkpointed)
  std::uint64_t generation_ = 0;    // derived (not checkpointed)
  // the active level (two levels only; not checkpointed: no bit depends on it)
  double margin_, margin_a_; // the constructor's margin, the active pairs' now
  std::uint64_t tests_ = 0;  // update_counted calls since the last filtering
  std::uint64_t build_tests_ = 0; // and since the last build
  bool dormant_ = false;          // see split()
  bool keep_split_ = false;       // invalidate(): the next build keeps dormant_
  bool filtered_ = false; // false: the active pairs mirror the candidates
  // a bound on max_i eps_i against the candidates at the last filtering (sheared box; infinity:
  // none), which makes MoveTest::candidates_pass
  double eps_at_filter_ = 0.0;
  std::uint64_t refilters_ = 0;
  Reference act_; // the active pairs'
  std::vector<std::int32_t> start_a_, nbr_a_;
  std::vector<std::uint8_t> keep_; // filter scratch: whether each candidate stays
  // cell-list scratch (kept to avoid allocation on rebuild)
  std::vector<std::int32_t> cell_head_, cell_next_, cell_of_;
  std::vector<double> ux_, uy_;
};

} // namespace shearjam
