#pragma once
// A sheared system built from a Config: particles, box, neighbour list, integrator.
#include <csignal>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/checkpoint.hpp"
#include "shearjam/config.hpp"
#include "shearjam/integrator.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/observables.hpp"
#include "shearjam/particles.hpp"
#include "shearjam/reorder.hpp"

namespace shearjam {

// Default Verlet skin (units of 2R_s) by shape, from the Skin benchmark (README, Performance):
// disks 0.2, rods 0.3. Forces do not depend on the skin at all (listed pairs that do not touch
// add exact zeros, in the same order), so it only trades list length against rebuilds.
inline double default_skin(double alpha) { return alpha > 0.0 ? 0.3 : 0.2; }
inline constexpr double kAutoSkin = -1.0; // System: use default_skin(alpha)
// The margin of the list's active level (NeighborList, two levels): the forces read only the
// listed pairs within d_ij + margin at their last filtering. Speed alone, as the skin: no bit
// depends on it (docs/performance.md, session 24).
// 0.01 for every shape: the fastest of 0.003-0.02 for disks (N = 1024: 2.03 active pairs per
// particle of 2.55 listed, a filtering every ~270 steps at rate 1e-4) and as fast as any for
// rods at alpha = 4 and 0.01.
inline double default_margin(double /*alpha*/) { return 0.01; }

// The state of one run: particles, box, neighbour list, integrator, step counter.
struct System {
  Config config;
  Particles particles;
  Box box;
  NeighborList nlist;
  Heun heun;
  Sampler sampler; // contact statistics of the sampled configurations, binned for system.alpha
  std::int64_t step = 0;
  // Systems of at least this many particles are renumbered along rows every kReorderEvery-th
  // list rebuild (reorder.hpp; tests lower it). Set before the first step.
  std::int64_t reorder_min = kReorderMin;

  // Builds the system and its starting configuration: random placement (seeded), or with
  // init.from the last frame of that GSD file (its Lees-Edwards offset included). Throws
  // ConfigError when the box is too small or the file does not fit the configuration,
  // PlacementError when placement fails.
  explicit System(const Config& c, double skin = kAutoSkin);
  // Restores the state saved in a checkpoint, which must belong to this configuration.
  System(const Config& c, const RunState& saved, double skin = kAutoSkin);

  // The dynamical part of a checkpoint (samples, trajectory and wall time are the caller's).
  RunState state() const;

  double strain() const { return heun.strain_at(step); }
  // Threads of the step loop (1 = serial; the results are the same bits for any count).
  void set_threads(int t) {
    heun.set_threads(t);
    nlist.set_threads(t);
  }
  void advance(Sample* sample) {
    heun.step(particles, box, nlist, step++, sample, &sampler);
    if (nlist.builds() / kReorderEvery != reorder_epoch_) reorder();
  }
  // Advances up to k unsampled steps, fewer if *stop (when given) becomes nonzero, and returns
  // how many: the same bits as that many advance(nullptr), with the disks' common turn applied
  // once at the end (Heun::defer_turns; also when a step throws), so p.theta is current
  // whenever the call is not running.
  std::int64_t advance_unsampled(std::int64_t k, const volatile std::sig_atomic_t* stop = nullptr);
  // Samples the current configuration without advancing.
  void sample_now(Sample& out) { heun.sample_only(particles, box, nlist, step, out, &sampler); }

  // Advances to step `end`, appending a Sample of every configuration whose step is a positive
  // multiple of `every` (including `end` itself). on_progress, if given, is called every 1024
  // steps.
  void advance_sampled(std::int64_t end, std::int64_t every, std::vector<Sample>& out,
                       const std::function<void(const System&)>& on_progress = {});

private:
  // After a step whose rebuild completed a multiple of kReorderEvery: renumber (large systems)
  // and invalidate the list. At every step boundary reorder_epoch_ == builds / kReorderEvery,
  // so a restored system continues the same sequence.
  void reorder();
  std::uint64_t reorder_epoch_ = 0;
};

// Steps for a strain interval: round(strain / (rate dt)), at least 1.
std::int64_t steps_for(double strain, double rate, double dt);

} // namespace shearjam
