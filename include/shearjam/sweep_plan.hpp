#pragma once
// Sweep plans: a base configuration (the sections and keys of `shearjam run`) plus a [sweep]
// section whose keys are lists or {start, stop, step} ranges for any config key. The product
// of the axes gives the state points, each an ordinary run directory with a readable name
// (alpha=4/phi=0.9000/rate=1e-05/seed=1). [sweep.follow."section.key"] gives keys that change
// together with one axis (a strain and discard per rate), one value per value of that axis; they
// are not part of the names. `command = "jam"` in [sweep] makes every point a `shearjam jam`
// compression instead of a shear run. Every point is validated when the plan is read.
#include <string>
#include <vector>

#include "shearjam/config.hpp"

namespace shearjam {

// Largest plan (points, and values of one range axis); more is refused before anything is built.
inline constexpr long kMaxSweepPoints = 100000;

struct SweepPoint {
  std::string name;                   // relative run directory
  std::vector<std::string> overrides; // section.key=value of this point's axis values
  Config config;                      // resolved and validated
  std::vector<std::size_t> index;     // position on each axis (plan.axes order)
  int depends_on = -1;                // [init] from = "previous": the point at the next higher rate
  double cost_seconds = 0;            // estimated single-core wall time
};

struct SweepPlan {
  std::string command = "run";   // [sweep] command: "run" (shear) or "jam" (compression)
  std::vector<std::string> axes; // config keys swept, in plan order
  std::vector<SweepPoint> points;
  bool init_previous = false;
};

// Throws ConfigError naming the key (and the point) for an unknown key, an empty or malformed
// axis, or a value out of range in any point.
SweepPlan parse_sweep_plan(const std::string& toml_text, const std::string& source);

// Single-core wall-time estimate of a run (seconds), from the benchmarks in the README:
// ~65 ns per particle-step for disks, ~170 ns for rods.
double estimated_cost_seconds(const Config& c);
// The same for a `shearjam jam` compression, a coarse guess from the runs in the README:
// disks ~4 ms per particle (N = 256: 0.5-1.3 s); rods ~N^2 s, since 0.2.4 every verdict waits
// for equilibrium and a near-jammed rod packing takes 1e7-1e8 FIRE iterations to get there
// (alpha = 1, 2, N = 64: 7-10 min per compression ending unconverged at 1e7 iterations per
// minimisation, about an hour at the 1e8 that suffice); its iterations vary tenfold between seeds.
double estimated_jam_cost_seconds(const Config& c);

} // namespace shearjam
