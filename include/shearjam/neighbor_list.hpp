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
  // skin > 0, units of 2R_s.
  explicit NeighborList(double skin = 0.4) : skin_(skin) {}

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
  bool update(const Particles& p, const Box& box, double gamma_total, bool disks = false) {
    MoveTest t = move_test(p, box, gamma_total);
    t.disks = disks;
    if (built_ && passes(t, p)) return false;
    build(p, box, gamma_total);
    return true;
  }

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
  bool update_counted(const Particles& p, const Box& box, double gamma_total, const MoveTest& t,
                      std::int64_t moved) {
    if (built_ && t.ok && moved == 0) return false;
    build(p, box, gamma_total);
    return true;
  }

  // CSR half list: neighbours of i are nbr()[start()[i] .. start()[i+1]), all j > i.
  const std::vector<std::int32_t>& start() const { return start_; }
  const std::vector<std::int32_t>& nbr() const { return nbr_; }
  // The same pairs as a flat list: pair k is (first()[k], nbr()[k]), in the CSR order.
  const std::vector<std::int32_t>& first() const { return first_; }
  std::size_t pairs() const { return nbr_.size(); }
  // Identifies the list's current contents, unique in the process (a new value at every build
  // and restore; a copy keeps it): what derived views of the list (block_split.hpp) key on.
  std::uint64_t generation() const { return generation_; }
  std::uint64_t builds() const { return builds_; }
  double skin() const { return skin_; }
  // Threads for update() and build() (the list and every decision are the same for any count).
  void set_threads(int t) { threads_ = t < 1 ? 1 : t; }
  // Largest centre-centre distance at which two particles can be listed.
  double list_range(const Particles& p) const;
  void invalidate() { built_ = false; }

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
    return {built_, builds_, gamma_ref_, dmax_, xr_, yr_, thr_, start_, nbr_, Lx_ref_, Ly_ref_};
  }
  // Restores a saved state; the particle count must match the arrays.
  void restore(State s) {
    built_ = s.built;
    builds_ = s.builds;
    gamma_ref_ = s.gamma_ref;
    dmax_ = s.dmax;
    xr_ = std::move(s.xr);
    yr_ = std::move(s.yr);
    thr_ = std::move(s.thr);
    start_ = std::move(s.start);
    nbr_ = std::move(s.nbr);
    Lx_ref_ = s.Lx_ref;
    Ly_ref_ = s.Ly_ref;
    range_ = -1.0;
    fill_first();
  }

private:
  MoveTest sheared_test(double gamma_total) const;
  MoveTest scaled_test(const Particles& p, const Box& box) const;
  bool passes(const MoveTest& t, const Particles& p) const; // t.ok and no particle over it

  void fill_first(); // first_ from start_ and nbr_; a new generation_

  double skin_;
  int threads_ = 1;
  bool built_ = false;
  std::uint64_t builds_ = 0;
  double gamma_ref_ = 0.0;
  double Lx_ref_ = 0.0, Ly_ref_ = 0.0; // box sides at build
  mutable double range_ = -1.0;        // list_range of the particles, cached by scaled_test
  double dmax_ = 0.0;                  // largest R_i + R_j
  Doubles xr_, yr_, thr_;  // reference state at build
  std::vector<std::int32_t> start_, nbr_;
  std::vector<std::int32_t> first_; // derived from start_ (not checkpointed)
  std::uint64_t generation_ = 0;    // derived (not checkpointed)
  // cell-list scratch (kept to avoid allocation on rebuild)
  std::vector<std::int32_t> cell_head_, cell_next_, cell_of_;
  std::vector<double> ux_, uy_;
};

} // namespace shearjam
