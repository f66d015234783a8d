#pragma once
// Checkpoints: the complete state of a run at a step boundary, enough to continue it bit for
// bit (particles, box, neighbour-list reference state and pair order, samples so far, where
// the trajectory file stands). File layout, all little-endian:
//   "SHJMCKPT" | u32 format version | u32 CRC-32 of the payload | u64 payload bytes | payload
// Written atomically (temporary file, fsync, rename, directory fsync); the checkpoint it
// replaces is kept as <path>.prev. A file that is truncated, corrupt, foreign or of another
// format version is refused with a CheckpointError and never loaded.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "shearjam/angle_histogram.hpp"
#include "shearjam/gsd.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/observables.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

class CheckpointError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// 2: contact statistics; 3: particle tags (reorder.hpp); 4: rectangular boxes (pure shear: Ly,
// the box origin L0 and the list's box at its build). Versions 2 and 3 are still read (tags
// empty: the identity; a square box that never changed).
inline constexpr std::uint32_t kCheckpointVersion = 4;

struct RunState {
  std::string config_toml;  // resolved configuration of the run (to_toml)
  std::int64_t step = 0;    // Heun steps done
  double box_strain_origin = 0.0; // Lees-Edwards strain of the starting configuration
  Particles particles;
  double Lx = 0.0, Ly = 0.0, gamma = 0.0; // box
  double L0 = 0.0; // side of the square box at step 0, the origin of flows that deform the box
  NeighborList::State nlist;
  std::vector<Sample> samples;   // every sample so far, in order
  GsdFileState trajectory;       // trajectory.gsd as of this step (frames = 0: none)
  double wall_seconds = 0.0;     // wall time spent on the run so far
  AngleHistogram::State angles;  // steady-state contact-angle histograms
};

// Writes the checkpoint atomically; the previous file at path, if any, becomes path + ".prev".
// Throws std::runtime_error on I/O failure (the previous checkpoint is untouched).
void save_checkpoint(const std::string& path, const RunState& s);

// Reads and verifies a checkpoint. Throws CheckpointError saying what is wrong.
RunState load_checkpoint(const std::string& path);

} // namespace shearjam
