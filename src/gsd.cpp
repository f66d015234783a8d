#include "shearjam/gsd.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include "gsd_format.hpp"
#include "shearjam/atomic_file.hpp"
#include "shearjam/fault.hpp"
#include "shearjam/version.hpp"

namespace shearjam {
using namespace gsd_format;
namespace {

std::vector<char> namelist_block() {
  std::vector<char> b;
  for (const auto& n : names()) {
    b.insert(b.end(), n.begin(), n.end());
    b.push_back('\0');
  }
  const std::size_t segments = b.size() / kNameSegment + 1; // at least one terminating 0
  b.resize(segments * kNameSegment, '\0');
  return b;
}

struct Chunk {
  std::uint16_t id;
  std::uint8_t type;
  std::uint64_t N;
  std::uint32_t M;
  std::vector<char> bytes;
};

template <class T> Chunk chunk(std::uint16_t id, std::uint8_t type, std::uint64_t N,
                               std::uint32_t M, const std::vector<T>& v) {
  Chunk c{id, type, N, M, {}};
  c.bytes.resize(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(c.bytes.data(), v.data(), c.bytes.size());
  return c;
}

// Rows of NUL-terminated strings padded to a common width (schema: int8 NT x M).
Chunk string_table(std::uint16_t id, const std::vector<std::string>& rows) {
  std::size_t m = 1;
  for (const auto& r : rows) m = std::max(m, r.size() + 1);
  Chunk c{id, I8, rows.size(), static_cast<std::uint32_t>(m), std::vector<char>(rows.size() * m, '\0')};
  for (std::size_t i = 0; i < rows.size(); ++i) std::memcpy(&c.bytes[i * m], rows[i].data(), rows[i].size());
  return c;
}

std::vector<Chunk> frame_chunks(const GsdFrame& f) {
  const std::size_t n = f.x.size();
  const double L = f.L, Ly = f.Ly > 0.0 ? f.Ly : f.L, g = f.gamma;
  std::vector<float> pos(3 * n), quat(4 * n);
  std::vector<std::uint32_t> typeid_(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Centre the box on the origin and fold x along the lattice vector (L, 0) into the tilted
    // cell: -L/2 <= x - gamma y < L/2 (schema-hoomd.rst, particles/position).
    const double yc = f.y[i] - 0.5 * Ly;
    double xc = f.x[i] - 0.5 * L;
    xc -= L * std::floor((xc - g * yc) / L + 0.5);
    pos[3 * i] = static_cast<float>(xc);
    pos[3 * i + 1] = static_cast<float>(yc);
    pos[3 * i + 2] = 0.0f;
    quat[4 * i] = static_cast<float>(std::cos(0.5 * f.theta[i]));
    quat[4 * i + 1] = quat[4 * i + 2] = 0.0f;
    quat[4 * i + 3] = static_cast<float>(std::sin(0.5 * f.theta[i]));
    typeid_[i] = f.type[i];
  }
  std::vector<std::string> types, shapes;
  for (std::size_t t = 0; t < f.type_R.size(); ++t) {
    types.push_back(t == 0 ? "small" : "big");
    nlohmann::json s;
    if (f.type_a[t] > 0.0) {
      s = {{"type", "Polygon"},
           {"rounding_radius", f.type_R[t]},
           {"vertices", {{-f.type_a[t], 0.0}, {f.type_a[t], 0.0}}}};
    } else {
      s = {{"type", "Sphere"}, {"diameter", 2.0 * f.type_R[t]}};
    }
    shapes.push_back(s.dump());
  }
  const std::vector<float> box = {static_cast<float>(L), static_cast<float>(Ly), 0.0f,
                                  static_cast<float>(g), 0.0f, 0.0f};
  std::vector<Chunk> c;
  c.push_back(chunk(BOX, F32, 6, 1, box));
  c.push_back(chunk(DIM, U8, 1, 1, std::vector<std::uint8_t>{2}));
  c.push_back(chunk(STEP, U64, 1, 1, std::vector<std::uint64_t>{f.step}));
  c.push_back(chunk(LTHETA, F64, n, 1, f.theta));
  c.push_back(chunk(LX, F64, n, 1, f.x));
  c.push_back(chunk(LY, F64, n, 1, f.y));
  c.push_back(chunk(LL, F64, 1, 1, std::vector<double>{L}));
  c.push_back(chunk(LCRC, U32, 1, 1, std::vector<std::uint32_t>{log_crc(f.x, f.y, f.theta, L, g, f.strain)}));
  c.push_back(chunk(LGAMMA, F64, 1, 1, std::vector<double>{g}));
  c.push_back(chunk(LSTRAIN, F64, 1, 1, std::vector<double>{f.strain}));
  c.push_back(chunk(PN, U32, 1, 1, std::vector<std::uint32_t>{static_cast<std::uint32_t>(n)}));
  c.push_back(chunk(ORIENT, F32, n, 4, quat));
  c.push_back(chunk(POS, F32, n, 3, pos));
  c.push_back(string_table(SHAPES, shapes));
  c.push_back(chunk(TYPEID, U32, n, 1, typeid_));
  c.push_back(string_table(TYPES, types));
  return c;
}

} // namespace

GsdFrame make_frame(const Particles& p, const Box& box, std::uint64_t step, double strain) {
  GsdFrame f;
  f.step = step;
  f.strain = strain;
  f.L = box.Lx;
  f.Ly = box.Ly;
  f.gamma = box.gamma;
  f.x.assign(p.x.begin(), p.x.end());
  f.y.assign(p.y.begin(), p.y.end());
  f.theta.assign(p.theta.begin(), p.theta.end());
  f.type = p.type;
  if (!p.tag.empty()) // renumbered in memory (reorder.hpp): each particle back at its index
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto t = static_cast<std::size_t>(p.tag[k]);
      f.x[t] = p.x[k];
      f.y[t] = p.y[k];
      f.theta[t] = p.theta[k];
      f.type[t] = p.type[k];
    }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t t = p.type[i];
    if (t >= f.type_R.size()) {
      f.type_R.resize(t + 1, 0.0);
      f.type_a.resize(t + 1, 0.0);
    }
    if (f.type_R[t] == 0.0) {
      f.type_R[t] = p.R[i];
      f.type_a[t] = p.a[i];
    }
  }
  return f;
}

GsdWriter::~GsdWriter() { close(); }
GsdWriter::GsdWriter(GsdWriter&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)), st_(o.st_) {
  o.fd_ = -1;
}
GsdWriter& GsdWriter::operator=(GsdWriter&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    st_ = o.st_;
    o.fd_ = -1;
  }
  return *this;
}

void GsdWriter::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void GsdWriter::write_index_header() {
  Header h{};
  h.magic = kMagic;
  h.index_location = st_.index_location;
  h.index_allocated_entries = st_.index_allocated;
  h.namelist_location = kHeaderSize;
  h.namelist_allocated_entries = namelist_block().size() / kNameSegment;
  h.schema_version = kSchemaVersion;
  h.gsd_version = kGsdVersion;
  const std::string app = std::string("shearjam ") + kVersion;
  std::memcpy(h.application, app.data(), std::min<std::size_t>(app.size(), 63));
  std::memcpy(h.schema, "hoomd", 5);
  pwrite_all(fd_, &h, sizeof h, 0, path_);
}

GsdWriter GsdWriter::create(const std::string& path) {
  GsdWriter w;
  w.path_ = path;
  w.fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (w.fd_ < 0) io_fail("cannot create", path);
  const auto nl = namelist_block();
  w.st_.index_location = kHeaderSize + nl.size();
  w.st_.index_allocated = kInitialIndexEntries;
  w.st_.file_size = w.st_.index_location + kInitialIndexEntries * kEntrySize;
  pwrite_all(w.fd_, nl.data(), nl.size(), kHeaderSize, path);
  const std::vector<char> zero(kInitialIndexEntries * kEntrySize, '\0');
  pwrite_all(w.fd_, zero.data(), zero.size(), w.st_.index_location, path);
  sync(w.fd_, path);
  w.write_index_header(); // the header last: until here the file is not a GSD file at all
  sync(w.fd_, path);
  return w;
}

GsdWriter GsdWriter::resume(const std::string& path, const GsdFileState& s) {
  GsdWriter w;
  w.path_ = path;
  w.fd_ = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (w.fd_ < 0) io_fail("cannot reopen trajectory", path);
  struct stat sb {};
  if (::fstat(w.fd_, &sb) != 0) io_fail("cannot stat", path);
  Header h{};
  if (static_cast<std::uint64_t>(sb.st_size) < s.file_size || sb.st_size < static_cast<off_t>(kHeaderSize))
    throw GsdError(fmt::format("{}: shorter than at the checkpoint ({} < {} bytes); the trajectory "
                               "was truncated or replaced, so the run cannot continue exactly",
                               path, static_cast<long long>(sb.st_size), s.file_size));
  pread_all(w.fd_, &h, sizeof h, 0, path);
  if (h.magic != kMagic || h.namelist_location != kHeaderSize)
    throw GsdError(fmt::format("{}: not the trajectory this run wrote", path));
  // Drop every index entry written after the checkpoint, restore the header, cut the tail.
  if (s.index_allocated > s.index_entries) {
    const std::vector<char> zero((s.index_allocated - s.index_entries) * kEntrySize, '\0');
    pwrite_all(w.fd_, zero.data(), zero.size(), s.index_location + s.index_entries * kEntrySize, path);
  }
  w.st_ = s;
  w.write_index_header();
  if (::ftruncate(w.fd_, static_cast<off_t>(s.file_size)) != 0) io_fail("cannot truncate", path);
  sync(w.fd_, path);
  return w;
}

void GsdWriter::append(const GsdFrame& f) {
  if (fd_ < 0) throw GsdError("GSD writer is not open");
  const auto chunks = frame_chunks(f);
  // Grow the index first (a copy at the end of the file, then the header points to it).
  if (st_.index_entries + chunks.size() > st_.index_allocated) {
    std::uint64_t alloc = st_.index_allocated;
    while (st_.index_entries + chunks.size() > alloc) alloc *= 2;
    std::vector<char> idx(alloc * kEntrySize, '\0');
    pread_all(fd_, idx.data(), st_.index_entries * kEntrySize, st_.index_location, path_);
    const std::uint64_t loc = st_.file_size;
    pwrite_all(fd_, idx.data(), idx.size(), loc, path_);
    sync(fd_, path_);
    st_.index_location = loc;
    st_.index_allocated = alloc;
    st_.file_size = loc + idx.size();
    write_index_header();
    sync(fd_, path_);
  }
  std::vector<Entry> entries;
  std::uint64_t off = st_.file_size;
  for (const auto& c : chunks) {
    entries.push_back({st_.frames, c.N, static_cast<std::int64_t>(off), c.M, c.id, c.type, 0});
    if (!c.bytes.empty()) pwrite_all(fd_, c.bytes.data(), c.bytes.size(), off, path_);
    off += c.bytes.size();
  }
  sync(fd_, path_);
  fault_point("trajectory"); // test hook: a kill between the data and the index
  pwrite_all(fd_, entries.data(), entries.size() * sizeof(Entry),
             st_.index_location + st_.index_entries * kEntrySize, path_);
  sync(fd_, path_);
  st_.file_size = off;
  st_.index_entries += entries.size();
  st_.frames += 1;
}

void write_gsd_snapshot(const std::string& path, const GsdFrame& f) {
  replace_file_atomic(path, [&](const std::string& tmp) {
    GsdWriter w = GsdWriter::create(tmp);
    w.append(f);
    w.close();
  });
}

} // namespace shearjam
