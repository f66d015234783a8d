#pragma once
// A sheared system built from a Config, and the run driver behind `shearjam run`.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shearjam/box.hpp"
#include "shearjam/config.hpp"
#include "shearjam/integrator.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/observables.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

// Default Verlet skin (units of 2R_s); see bench/ for the measurement behind it.
inline constexpr double kDefaultSkin = 0.5;

// The state of one run: particles, box, neighbour list, integrator, step counter.
struct System {
  Config config;
  Particles particles;
  Box box;
  NeighborList nlist;
  Heun heun;
  std::int64_t step = 0;

  // Builds the system and places particles randomly (seeded). Throws ConfigError when the box
  // is too small for the particles, PlacementError when placement fails.
  explicit System(const Config& c, double skin = kDefaultSkin);

  double strain() const { return heun.strain_at(step); }
  void advance(Sample* sample) { heun.step(particles, box, nlist, step++, sample); }

  // Advances to step `end`, appending a Sample of every configuration whose step is a positive
  // multiple of `every` (including `end` itself). on_progress, if given, is called every 1024
  // steps.
  void advance_sampled(std::int64_t end, std::int64_t every, std::vector<Sample>& out,
                       const std::function<void(const System&)>& on_progress = {});
};

// Steps for a strain interval: round(strain / (rate dt)), at least 1.
std::int64_t steps_for(double strain, double rate, double dt);

struct RunOptions {
  std::string out_dir; // empty: config.output.dir
  bool force = false;  // overwrite a directory that holds another run
  bool quiet = false;  // no progress output
};

// Runs the configured shear to completion and writes config.toml, summary.json,
// timeseries.h5 and final.h5 into the output directory. Returns the summary.
// Throws ConfigError (bad input, nothing written), BlowUp, or std::runtime_error.
nlohmann::json run(const Config& c, const RunOptions& opt);

} // namespace shearjam
