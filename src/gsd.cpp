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

#include "shearjam/atomic_file.hpp"
#include "shearjam/fault.hpp"
#include "shearjam/version.hpp"

namespace shearjam {
namespace {

constexpr std::uint64_t kMagic = 0x65DF65DF65DF65DFull;
constexpr std::uint32_t kGsdVersion = 2u << 16;           // file layer 2.0
constexpr std::uint32_t kSchemaVersion = (1u << 16) | 4u; // hoomd schema 1.4
constexpr std::uint64_t kHeaderSize = 256, kEntrySize = 32, kNameSegment = 64;
constexpr std::uint64_t kInitialIndexEntries = 256;

// gsd type ids (file-layer.rst)
enum : std::uint8_t { U8 = 1, U32 = 3, U64 = 4, I8 = 5, F32 = 9, F64 = 10 };
std::size_t type_size(std::uint8_t t) {
  switch (t) {
  case 1: case 5: return 1;
  case 2: case 6: return 2;
  case 3: case 7: case 9: return 4;
  case 4: case 8: case 10: return 8;
  default: return 0;
  }
}

// Chunk names, sorted; a name's id is its position (index entries are sorted by frame, id).
const std::vector<std::string>& names() {
  static const std::vector<std::string> n = {
      "configuration/box",        "configuration/dimensions", "configuration/step",
      "log/particles/shearjam/theta", "log/particles/shearjam/x", "log/particles/shearjam/y",
      "log/shearjam/L",           "log/shearjam/lees_edwards_offset", "log/shearjam/strain",
      "particles/N",              "particles/orientation",    "particles/position",
      "particles/type_shapes",    "particles/typeid",         "particles/types"};
  return n;
}
enum Id : std::uint16_t {
  BOX, DIM, STEP, LTHETA, LX, LY, LL, LGAMMA, LSTRAIN, PN, ORIENT, POS, SHAPES, TYPEID, TYPES,
  NIDS
};

#pragma pack(push, 1)
struct Header {
  std::uint64_t magic, index_location, index_allocated_entries, namelist_location,
      namelist_allocated_entries;
  std::uint32_t schema_version, gsd_version;
  char application[64], schema[64], reserved[80];
};
struct Entry {
  std::uint64_t frame, N;
  std::int64_t location;
  std::uint32_t M;
  std::uint16_t id;
  std::uint8_t type, flags;
};
#pragma pack(pop)
static_assert(sizeof(Header) == kHeaderSize && sizeof(Entry) == kEntrySize);

[[noreturn]] void io_fail(const std::string& what, const std::string& path) {
  throw GsdError(fmt::format("{} {}: {}", what, path, std::strerror(errno)));
}

void pwrite_all(int fd, const void* buf, std::size_t n, std::uint64_t off, const std::string& path) {
  const char* p = static_cast<const char*>(buf);
  while (n > 0) {
    const ssize_t w = ::pwrite(fd, p, n, static_cast<off_t>(off));
    if (w < 0) {
      if (errno == EINTR) continue;
      io_fail("cannot write", path);
    }
    p += w;
    n -= static_cast<std::size_t>(w);
    off += static_cast<std::uint64_t>(w);
  }
}

void pread_all(int fd, void* buf, std::size_t n, std::uint64_t off, const std::string& path) {
  char* p = static_cast<char*>(buf);
  while (n > 0) {
    const ssize_t r = ::pread(fd, p, n, static_cast<off_t>(off));
    if (r < 0) {
      if (errno == EINTR) continue;
      io_fail("cannot read", path);
    }
    if (r == 0) throw GsdError(fmt::format("{}: not a valid GSD file (truncated)", path));
    p += r;
    n -= static_cast<std::size_t>(r);
    off += static_cast<std::uint64_t>(r);
  }
}

void sync(int fd, const std::string& path) {
  if (::fsync(fd) != 0) io_fail("cannot fsync", path);
}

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
  const double L = f.L, g = f.gamma;
  std::vector<float> pos(3 * n), quat(4 * n);
  std::vector<std::uint32_t> typeid_(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Centre the box on the origin and fold x along the lattice vector (L, 0) into the tilted
    // cell: -L/2 <= x - gamma y < L/2 (schema-hoomd.rst, particles/position).
    const double yc = f.y[i] - 0.5 * L;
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
  const std::vector<float> box = {static_cast<float>(L), static_cast<float>(L), 0.0f,
                                  static_cast<float>(g), 0.0f, 0.0f};
  std::vector<Chunk> c;
  c.push_back(chunk(BOX, F32, 6, 1, box));
  c.push_back(chunk(DIM, U8, 1, 1, std::vector<std::uint8_t>{2}));
  c.push_back(chunk(STEP, U64, 1, 1, std::vector<std::uint64_t>{f.step}));
  c.push_back(chunk(LTHETA, F64, n, 1, f.theta));
  c.push_back(chunk(LX, F64, n, 1, f.x));
  c.push_back(chunk(LY, F64, n, 1, f.y));
  c.push_back(chunk(LL, F64, 1, 1, std::vector<double>{L}));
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
  f.L = box.L;
  f.gamma = box.gamma;
  f.x = p.x;
  f.y = p.y;
  f.theta = p.theta;
  f.type = p.type;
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

namespace {

struct Reader {
  std::string path;
  int fd = -1;
  Header h{};
  std::vector<std::string> namelist;
  std::vector<Entry> index;
  std::uint64_t size = 0;

  explicit Reader(const std::string& p) : path(p) {
    fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) io_fail("cannot open", p);
    struct stat sb {};
    if (::fstat(fd, &sb) != 0) io_fail("cannot stat", p);
    size = static_cast<std::uint64_t>(sb.st_size);
    if (size < kHeaderSize) bad("shorter than a GSD header");
    pread_all(fd, &h, sizeof h, 0, p);
    if (h.magic != kMagic) bad("not a GSD file (wrong magic number)");
    if (h.gsd_version < (1u << 16) || h.gsd_version >= (3u << 16))
      bad(fmt::format("unsupported GSD version {}.{}", h.gsd_version >> 16, h.gsd_version & 0xffff));
    if (std::string(h.schema, strnlen(h.schema, 64)) != "hoomd") bad("not a hoomd-schema GSD file");
    const std::uint64_t nl_bytes = h.namelist_allocated_entries * kNameSegment;
    if (h.namelist_location + nl_bytes > size || h.index_location + h.index_allocated_entries * kEntrySize > size)
      bad("truncated (index or name list beyond the end of the file)");
    std::vector<char> nl(nl_bytes);
    if (nl_bytes) pread_all(fd, nl.data(), nl_bytes, h.namelist_location, p);
    for (std::size_t i = 0; i < nl.size() && nl[i] != '\0';) {
      const std::size_t len = strnlen(&nl[i], nl.size() - i);
      namelist.emplace_back(&nl[i], len);
      i += len + 1;
    }
    std::vector<Entry> all(h.index_allocated_entries);
    if (!all.empty()) pread_all(fd, all.data(), all.size() * kEntrySize, h.index_location, p);
    for (const auto& e : all) {
      if (e.location == 0) break;
      const std::size_t ts = type_size(e.type);
      if (ts == 0 || e.id >= namelist.size() || (!index.empty() && e.frame < index.back().frame) ||
          static_cast<std::uint64_t>(e.location) + e.N * e.M * ts > size)
        bad("corrupt index entry");
      index.push_back(e);
    }
  }
  ~Reader() {
    if (fd >= 0) ::close(fd);
  }
  [[noreturn]] void bad(const std::string& what) const {
    throw GsdError(fmt::format("{}: {}", path, what));
  }
  std::uint64_t frames() const { return index.empty() ? 0 : index.back().frame + 1; }

  // The chunk `name` in `frame`, falling back to frame 0 as the hoomd schema prescribes.
  const Entry* find(std::uint64_t frame, const std::string& name) const {
    const auto it = std::find(namelist.begin(), namelist.end(), name);
    if (it == namelist.end()) return nullptr;
    const auto id = static_cast<std::uint16_t>(it - namelist.begin());
    for (std::uint64_t fr : {frame, std::uint64_t{0}})
      for (const auto& e : index)
        if (e.frame == fr && e.id == id) return &e;
    return nullptr;
  }
  template <class T> std::vector<T> read(std::uint64_t frame, const std::string& name,
                                         std::uint8_t type, std::uint64_t n, std::uint32_t m,
                                         bool required = true) const {
    const Entry* e = find(frame, name);
    if (!e) {
      if (required) bad(fmt::format("frame {} has no chunk {}", frame, name));
      return {};
    }
    if (e->type != type || (n && e->N != n) || (m && e->M != m))
      bad(fmt::format("chunk {} has an unexpected type or shape", name));
    std::vector<T> v(e->N * e->M);
    if (!v.empty()) pread_all(fd, v.data(), v.size() * sizeof(T), static_cast<std::uint64_t>(e->location), path);
    return v;
  }
};

} // namespace

std::uint64_t gsd_frame_count(const std::string& path) { return Reader(path).frames(); }

GsdFrame read_gsd_frame(const std::string& path, std::int64_t index) {
  const Reader r(path);
  const std::uint64_t nf = r.frames();
  if (nf == 0) r.bad("holds no frames");
  const std::uint64_t fr = index < 0 ? nf - 1 : static_cast<std::uint64_t>(index);
  if (fr >= nf) r.bad(fmt::format("has {} frames, no frame {}", nf, fr));
  GsdFrame f;
  const auto N = r.read<std::uint32_t>(fr, "particles/N", U32, 1, 1);
  const std::size_t n = N[0];
  const auto step = r.read<std::uint64_t>(fr, "configuration/step", U64, 1, 1, false);
  f.step = step.empty() ? 0 : step[0];
  const auto box = r.read<float>(fr, "configuration/box", F32, 6, 1);
  if (box[0] != box[1]) r.bad("box is not square (shearjam needs Lx = Ly)");
  auto d1 = [&](const char* name) {
    const auto v = r.read<double>(fr, name, F64, 1, 1, false);
    return v.empty() ? std::nan("") : v[0];
  };
  f.L = d1("log/shearjam/L");
  if (std::isnan(f.L)) f.L = box[0];
  f.gamma = d1("log/shearjam/lees_edwards_offset");
  if (std::isnan(f.gamma)) f.gamma = box[3];
  f.strain = d1("log/shearjam/strain");
  if (std::isnan(f.strain)) f.strain = 0.0;
  const auto tid = r.read<std::uint32_t>(fr, "particles/typeid", U32, n, 1, false);
  f.type.assign(n, 0);
  for (std::size_t i = 0; i < tid.size(); ++i) {
    if (tid[i] > 1) r.bad("particles/typeid holds a type other than 0 (small) and 1 (big)");
    f.type[i] = static_cast<std::uint8_t>(tid[i]);
  }
  f.x = r.read<double>(fr, "log/particles/shearjam/x", F64, n, 1, false);
  f.y = r.read<double>(fr, "log/particles/shearjam/y", F64, n, 1, false);
  f.theta = r.read<double>(fr, "log/particles/shearjam/theta", F64, n, 1, false);
  if (f.x.empty() || f.y.empty() || f.theta.empty()) {
    // Another writer's file: convert the centred single-precision HOOMD chunks.
    const auto pos = r.read<float>(fr, "particles/position", F32, n, 3);
    const auto q = r.read<float>(fr, "particles/orientation", F32, n, 4, false);
    Box b{f.L, f.gamma};
    f.x.resize(n);
    f.y.resize(n);
    f.theta.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      double x = pos[3 * i] + 0.5 * f.L, y = pos[3 * i + 1] + 0.5 * f.L;
      b.wrap(x, y);
      f.x[i] = x;
      f.y[i] = y;
      if (!q.empty()) f.theta[i] = 2.0 * std::atan2(q[4 * i + 3], q[4 * i]);
    }
  }
  const auto shapes = r.read<char>(fr, "particles/type_shapes", I8, 0, 0, false);
  const Entry* se = r.find(fr, "particles/type_shapes");
  if (se) {
    for (std::uint64_t t = 0; t < se->N; ++t) {
      const std::string row(&shapes[t * se->M], strnlen(&shapes[t * se->M], se->M));
      try {
        const auto j = nlohmann::json::parse(row);
        const std::string kind = j.value("type", "");
        if (kind == "Polygon") {
          f.type_R.push_back(j.at("rounding_radius").get<double>());
          f.type_a.push_back(std::abs(j.at("vertices").at(0).at(0).get<double>()));
        } else if (kind == "Sphere") {
          f.type_R.push_back(0.5 * j.at("diameter").get<double>());
          f.type_a.push_back(0.0);
        } else {
          r.bad(fmt::format("particles/type_shapes: type {} is neither Polygon nor Sphere", t));
        }
      } catch (const nlohmann::json::exception&) {
        r.bad(fmt::format("particles/type_shapes: type {} is not a valid shape", t));
      }
    }
  }
  return f;
}

} // namespace shearjam
