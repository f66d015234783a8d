#pragma once
// The run driver behind `shearjam run`: one state point from its configuration to its outputs,
// with checkpoints every output.checkpoint_every wall seconds, on a stop request and at the
// end, and exact continuation with resume. Files in the output directory:
//   config.toml      resolved configuration           timeseries.h5  samples so far
//   checkpoint.bin   latest checkpoint (+ .prev)      trajectory.gsd frames (trajectory_every)
//   final.gsd        final configuration              summary.json   written last, when done
#include <csignal>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "shearjam/config.hpp"
#include "shearjam/integrator.hpp"

namespace shearjam {

struct RunOptions {
  std::string out_dir; // empty: config.output.dir
  bool force = false;  // replace a directory that holds another run
  bool resume = false; // continue from the directory's checkpoint (or start if there is none)
  bool quiet = false;  // no progress output
  // Threads of the step loop: >= 1, or 0 for every core. Changes no result (parallel.hpp), so
  // it is an option of the invocation, not a config key: a state point's config, summary
  // observables and resume do not depend on the machine it ran on.
  int threads = 1;
  // Polled every step; when it becomes non-zero the run checkpoints and throws Interrupted.
  const volatile std::sig_atomic_t* stop = nullptr;
};

// The run stopped on request after writing a checkpoint at `step`.
class Interrupted : public RunStopped {
  using RunStopped::RunStopped;
};

struct RunResult {
  nlohmann::json summary;
  bool already_finished = false; // resume found the run complete and changed nothing
};

// Runs (or continues) the configured shear to completion. Throws ConfigError (bad input or a
// directory that holds another run; nothing written), CheckpointError (a checkpoint that
// cannot be used; nothing changed), BlowUp (the last good checkpoint is kept), Interrupted,
// or std::runtime_error (I/O).
RunResult run(const Config& c, const RunOptions& opt);

} // namespace shearjam
