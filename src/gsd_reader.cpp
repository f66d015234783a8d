// Reading GSD files: shearjam's own (exact doubles from the log/ chunks) and other writers'
// hoomd-schema files (single-precision positions and orientations).
#include "shearjam/gsd.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include "gsd_format.hpp"
#include "shearjam/box.hpp"
#include "shearjam/config.hpp"

namespace shearjam {
using namespace gsd_format;

namespace {

struct Reader {
  std::string path;
  int fd = -1;
  Header h{};
  std::vector<std::string> namelist;
  std::vector<Entry> index;
  std::uint64_t size = 0;

  explicit Reader(const std::string& p) : path(p) {
    // O_NONBLOCK: opening a FIFO must not hang; anything but a regular file is refused.
    fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) io_fail("cannot open", p);
    struct stat sb {};
    if (::fstat(fd, &sb) != 0) io_fail("cannot stat", p);
    if (!S_ISREG(sb.st_mode)) bad("is not a regular file");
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
  auto d1 = [&](const char* name) {
    const auto v = r.read<double>(fr, name, F64, 1, 1, false);
    return v.empty() ? std::nan("") : v[0];
  };
  f.L = d1("log/shearjam/L");
  if (std::isnan(f.L)) f.L = box[0];
  f.Ly = box[0] == box[1] ? f.L : static_cast<double>(box[1]);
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
  if (!f.x.empty() && !f.y.empty() && !f.theta.empty()) {
    // shearjam's own file: the exact state carries a CRC (files before 0.2.1 have none)
    const auto crc = r.read<std::uint32_t>(fr, "log/shearjam/crc32", U32, 1, 1, false);
    if (!crc.empty() && crc[0] != log_crc(f.x, f.y, f.theta, f.L, f.gamma, f.strain))
      r.bad(fmt::format("frame {}: the exact state (log/ chunks) fails its CRC-32: the file is damaged", fr));
  }
  if (f.x.empty() || f.y.empty() || f.theta.empty()) {
    // Another writer's file: convert the centred single-precision HOOMD chunks.
    const auto pos = r.read<float>(fr, "particles/position", F32, n, 3);
    const auto q = r.read<float>(fr, "particles/orientation", F32, n, 4, false);
    const Box b(f.L, f.Ly, f.gamma);
    f.x.resize(n);
    f.y.resize(n);
    f.theta.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      double x = pos[3 * i] + 0.5 * f.L, y = pos[3 * i + 1] + 0.5 * f.Ly;
      b.wrap(x, y);
      f.x[i] = x;
      f.y[i] = y;
      if (!q.empty()) f.theta[i] = 2.0 * std::atan2(q[4 * i + 3], q[4 * i]);
    }
  }
  // Values no configuration can hold: refused here rather than crashing whoever reads them.
  if (!(std::isfinite(f.L) && f.L > 0 && f.L <= kMaxBoxSide))
    r.bad(fmt::format("frame {}: box side {} is not a positive finite number (<= {:g})", fr, f.L, kMaxBoxSide));
  if (!(std::isfinite(f.Ly) && f.Ly > 0 && f.Ly <= kMaxBoxSide))
    r.bad(fmt::format("frame {}: box side Ly = {} is not a positive finite number (<= {:g})", fr, f.Ly, kMaxBoxSide));
  if (!std::isfinite(f.gamma) || !std::isfinite(f.strain))
    r.bad(fmt::format("frame {}: the Lees-Edwards offset or strain is not finite", fr));
  for (std::size_t i = 0; i < n; ++i) {
    const char* bad_coord = !std::isfinite(f.x[i]) ? "x" : !std::isfinite(f.y[i]) ? "y" : !std::isfinite(f.theta[i]) ? "theta" : nullptr;
    if (bad_coord) r.bad(fmt::format("frame {}: particle {} has a non-finite {}", fr, i, bad_coord));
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
      if (!(std::isfinite(f.type_R.back()) && f.type_R.back() > 0 && std::isfinite(f.type_a.back())))
        r.bad(fmt::format("particles/type_shapes: type {} has a radius or spine that is not a positive finite number", t));
    }
  }
  return f;
}

} // namespace shearjam
