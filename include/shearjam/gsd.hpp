#pragma once
// Configurations in the GSD file format (HOOMD-blue's, schema "hoomd" 1.4, file layer 2.0),
// written and read by our own code from the published specification (glotzerlab/gsd:
// doc/file-layer.rst, schema-hoomd.rst, shapes.rst), so OVITO, HOOMD and gsd.hoomd read them.
//
// Each frame holds the HOOMD chunks (configuration/{step,dimensions,box}, particles/{N,types,
// typeid,position,orientation,type_shapes}) in their single-precision, centred convention: the
// box tilt xy is the Lees-Edwards offset gamma, positions are wrapped into the tilted cell, an
// orientation is the quaternion (cos theta/2, 0, 0, sin theta/2), and a type is drawn as a
// two-vertex spheropolygon (a disk type, alpha = 0, as a sphere). Alongside, under log/, the
// exact double-precision state in shearjam's own frame (x, y in [0, L), theta unwrapped), so a
// configuration read back for [init] from is the one that was written, bit for bit.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "shearjam/box.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

class GsdError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct GsdFrame {
  std::uint64_t step = 0;
  double strain = 0.0;       // strain of the run at this frame
  double L = 0.0;            // box side along x (2R_s), exact (log/shearjam/L)
  // Box side along y: written to configuration/box only (single precision; pure shear's
  // frames are for viewing and analysis, never a starting configuration); read back as L when
  // the box is square, as that float otherwise. 0 when writing: the box is square.
  double Ly = 0.0;
  double gamma = 0.0;        // Lees-Edwards offset, (-1/2, 1/2]
  std::vector<double> x, y, theta; // shearjam's frame: x in [0, L), y in [0, Ly); theta radians
  std::vector<std::uint8_t> type;  // 0 small, 1 big
  std::vector<double> type_R, type_a; // per type: cap radius R and spine half-length A
};

// The frame of a particle state (type_R/type_a from the first particle of each type).
GsdFrame make_frame(const Particles& p, const Box& box, std::uint64_t step, double strain);

// Where an append-only trajectory file stands: enough to cut it back to exactly this point.
struct GsdFileState {
  std::uint64_t frames = 0, file_size = 0, index_location = 0, index_allocated = 0,
                index_entries = 0;
};

// Appends frames to a trajectory. Every append is committed with two fsyncs: the data chunks
// first, then the index entries in one small write, so after a kill at any moment the file
// holds a whole number of frames.
class GsdWriter {
public:
  GsdWriter() = default;
  ~GsdWriter();
  GsdWriter(const GsdWriter&) = delete;
  GsdWriter& operator=(const GsdWriter&) = delete;
  GsdWriter(GsdWriter&& o) noexcept;
  GsdWriter& operator=(GsdWriter&& o) noexcept;

  // Creates (or truncates) path with an empty index. Throws GsdError.
  static GsdWriter create(const std::string& path);
  // Reopens path and cuts it back to `state` (frames written after it are dropped), so that
  // further appends give the same bytes as a run never interrupted. Throws GsdError.
  static GsdWriter resume(const std::string& path, const GsdFileState& state);

  void append(const GsdFrame& f);
  GsdFileState state() const { return st_; }
  bool is_open() const { return fd_ >= 0; }
  void close();

private:
  void write_index_header();
  int fd_ = -1;
  std::string path_;
  GsdFileState st_;
};

// Writes a single-frame GSD file atomically (temporary file, fsync, rename).
void write_gsd_snapshot(const std::string& path, const GsdFrame& f);

// Number of frames in a GSD file. Throws GsdError for anything that is not a valid GSD file.
std::uint64_t gsd_frame_count(const std::string& path);

// Reads frame `index` (-1: the last). Uses the double-precision log/ chunks when present,
// else converts the HOOMD chunks. Throws GsdError naming the file and what is wrong.
GsdFrame read_gsd_frame(const std::string& path, std::int64_t index = -1);

} // namespace shearjam
