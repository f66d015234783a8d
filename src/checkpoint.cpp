#include "shearjam/checkpoint.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <unistd.h>
#include <zlib.h>

#include "shearjam/atomic_file.hpp"
#include "shearjam/fault.hpp"

namespace shearjam {
namespace {

constexpr char kMagic[8] = {'S', 'H', 'J', 'M', 'C', 'K', 'P', 'T'};
constexpr std::size_t kHeader = 24;

std::uint32_t crc_of(const char* data, std::size_t n) {
  uLong c = crc32(0L, Z_NULL, 0);
  while (n > 0) { // zlib takes 32-bit lengths
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    c = crc32(c, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(c);
}

class Writer {
public:
  template <class T> void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.append(p, sizeof(T));
  }
  template <class T, class A> void put_vec(const std::vector<T, A>& v) {
    put<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const char*>(v.data());
    buf_.append(p, v.size() * sizeof(T));
  }
  void put_str(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf_.append(s);
  }
  std::string& bytes() { return buf_; }

private:
  std::string buf_;
};

class Reader {
public:
  Reader(const char* p, std::size_t n, const std::string& path) : p_(p), end_(p + n), path_(path) {}
  template <class T> T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  template <class T, class A = std::allocator<T>> std::vector<T, A> get_vec() {
    const auto n = get<std::uint64_t>();
    if (n > static_cast<std::uint64_t>(end_ - p_) / sizeof(T)) fail();
    std::vector<T, A> v(n);
    if (n) std::memcpy(v.data(), p_, n * sizeof(T));
    p_ += n * sizeof(T);
    return v;
  }
  std::string get_str() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  bool done() const { return p_ == end_; }
  [[noreturn]] void fail() const {
    throw CheckpointError(fmt::format("checkpoint {}: inconsistent content (refused)", path_));
  }

private:
  void need(std::uint64_t n) const {
    if (n > static_cast<std::uint64_t>(end_ - p_)) fail();
  }
  const char* p_;
  const char* end_;
  std::string path_;
};

// The fields of a Sample in their fixed on-disk order.
template <class S, class F> void sample_fields(S& s, F&& f) {
  f(s.strain);
  for (auto& v : s.p_el) f(v);
  for (auto& v : s.p_dis) f(v);
  f(s.energy);
  f(s.Z);
  for (auto& v : s.contacts) f(v);
  f(s.nematic_c);
  f(s.nematic_s);
  f(s.rotation_rate);
  f(s.nonrattlers);
  f(s.z_nr);
  f(s.z_nr_once);
  f(s.ends);
  f(s.ends_flat);
  f(s.force_ends);
  for (auto& v : s.cos_m) f(v);
  for (auto& v : s.sin_m) f(v);
}

std::string encode(const RunState& s) {
  Writer w;
  w.put_str(s.config_toml);
  w.put(s.step);
  w.put(s.box_strain_origin);
  const Particles& p = s.particles;
  for (const auto* v : {&p.x, &p.y, &p.theta, &p.R, &p.a, &p.area, &p.I, &p.dI}) w.put_vec(*v);
  w.put_vec(p.type);
  w.put(s.Lx);
  w.put(s.gamma);
  const auto& nl = s.nlist;
  w.put<std::uint8_t>(nl.built ? 1 : 0);
  w.put(nl.builds);
  w.put(nl.gamma_ref);
  w.put(nl.dmax);
  w.put_vec(nl.xr);
  w.put_vec(nl.yr);
  w.put_vec(nl.thr);
  w.put_vec(nl.start);
  w.put_vec(nl.nbr);
  w.put<std::uint64_t>(s.samples.size());
  for (const auto& smp : s.samples) sample_fields(smp, [&](const double& v) { w.put(v); });
  const auto& t = s.trajectory;
  for (auto v : {t.frames, t.file_size, t.index_location, t.index_allocated, t.index_entries})
    w.put(v);
  w.put(s.wall_seconds);
  w.put(s.angles.width);
  w.put(s.angles.chunk_len);
  w.put(s.angles.samples);
  w.put_vec(s.angles.sums);
  w.put_vec(s.angles.counts);
  w.put_vec(p.tag); // version 3
  w.put(s.Ly);      // version 4
  w.put(s.L0);
  w.put(nl.Lx_ref);
  w.put(nl.Ly_ref);
  return std::move(w.bytes());
}

RunState decode(const char* data, std::size_t n, const std::string& path, std::uint32_t version) {
  Reader r(data, n, path);
  RunState s;
  s.config_toml = r.get_str();
  s.step = r.get<std::int64_t>();
  s.box_strain_origin = r.get<double>();
  Particles& p = s.particles;
  for (auto* v : {&p.x, &p.y, &p.theta, &p.R, &p.a, &p.area, &p.I, &p.dI}) *v = r.get_vec<double, LineAllocator<double>>();
  p.type = r.get_vec<std::uint8_t>();
  s.Lx = r.get<double>();
  s.gamma = r.get<double>();
  auto& nl = s.nlist;
  nl.built = r.get<std::uint8_t>() != 0;
  nl.builds = r.get<std::uint64_t>();
  nl.gamma_ref = r.get<double>();
  nl.dmax = r.get<double>();
  nl.xr = r.get_vec<double, LineAllocator<double>>();
  nl.yr = r.get_vec<double, LineAllocator<double>>();
  nl.thr = r.get_vec<double, LineAllocator<double>>();
  nl.start = r.get_vec<std::int32_t>();
  nl.nbr = r.get_vec<std::int32_t>();
  const auto ns = r.get<std::uint64_t>();
  if (ns > n / sizeof(double)) r.fail();
  s.samples.resize(ns);
  for (auto& smp : s.samples) sample_fields(smp, [&](double& v) { v = r.get<double>(); });
  auto& t = s.trajectory;
  for (auto* v : {&t.frames, &t.file_size, &t.index_location, &t.index_allocated, &t.index_entries})
    *v = r.get<std::uint64_t>();
  s.wall_seconds = r.get<double>();
  s.angles.width = r.get<std::uint64_t>();
  s.angles.chunk_len = r.get<std::uint64_t>();
  s.angles.samples = r.get<std::uint64_t>();
  s.angles.sums = r.get_vec<double>();
  s.angles.counts = r.get_vec<std::uint64_t>();
  if (version >= 3) p.tag = r.get_vec<std::int32_t>();
  if (version >= 4) {
    s.Ly = r.get<double>();
    s.L0 = r.get<double>();
    nl.Lx_ref = r.get<double>();
    nl.Ly_ref = r.get<double>();
  } else { // a square box that never changed
    s.Ly = nl.Lx_ref = nl.Ly_ref = s.Lx;
  }
  if (!r.done()) r.fail();
  if (s.angles.sums.size() != s.angles.counts.size() * s.angles.width) r.fail();
  // Structural consistency: every per-particle array has N entries, the pair list is sound.
  const std::size_t np = p.x.size();
  for (const auto* v : {&p.y, &p.theta, &p.R, &p.a, &p.area, &p.I, &p.dI})
    if (v->size() != np) r.fail();
  if (p.type.size() != np || s.step < 0 || !(s.Lx > 0.0) || !(s.Ly > 0.0) || !(s.L0 >= 0.0))
    r.fail();
  if (!p.tag.empty()) { // a permutation of 0 .. N-1
    if (p.tag.size() != np) r.fail();
    std::vector<char> seen(np, 0);
    for (auto tg : p.tag) {
      if (tg < 0 || static_cast<std::size_t>(tg) >= np || seen[static_cast<std::size_t>(tg)]) r.fail();
      seen[static_cast<std::size_t>(tg)] = 1;
    }
  }
  if (nl.built) {
    if (nl.xr.size() != np || nl.yr.size() != np || nl.thr.size() != np || nl.start.size() != np + 1 ||
        nl.start.front() != 0 || static_cast<std::size_t>(nl.start.back()) != nl.nbr.size())
      r.fail();
    for (auto j : nl.nbr)
      if (j < 0 || static_cast<std::size_t>(j) >= np) r.fail();
  }
  return s;
}

} // namespace

void save_checkpoint(const std::string& path, const RunState& s) {
  const std::string payload = encode(s);
  std::string file(kHeader, '\0');
  std::memcpy(&file[0], kMagic, 8);
  const std::uint32_t version = kCheckpointVersion, crc = crc_of(payload.data(), payload.size());
  const std::uint64_t size = payload.size();
  std::memcpy(&file[8], &version, 4);
  std::memcpy(&file[12], &crc, 4);
  std::memcpy(&file[16], &size, 8);
  file += payload;

  // Keep the checkpoint being replaced as .prev (a hard link, so no moment without one).
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path, ec)) {
    const std::string prev = path + ".prev", link_tmp = prev + ".tmp";
    fs::remove(link_tmp, ec);
    if (::link(path.c_str(), link_tmp.c_str()) == 0) std::rename(link_tmp.c_str(), prev.c_str());
  }
  replace_file_atomic(path, [&](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) throw std::runtime_error(fmt::format("cannot create {}: {}", tmp, std::strerror(errno)));
    auto put = [&](const char* p, std::size_t n) {
      while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) {
          const int e = errno;
          ::close(fd);
          throw std::runtime_error(fmt::format("cannot write {}: {}", tmp, std::strerror(e)));
        }
        p += w, n -= static_cast<std::size_t>(w);
      }
    };
    const std::size_t half = file.size() / 2;
    put(file.data(), half);
    fault_point("checkpoint"); // test hook: a kill in the middle of a checkpoint write
    put(file.data() + half, file.size() - half);
    if (::close(fd) != 0) throw std::runtime_error(fmt::format("cannot write {}: {}", tmp, std::strerror(errno)));
  });
}

RunState load_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(fmt::format("checkpoint {}: cannot be read", path));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string file = ss.str();
  if (file.size() < kHeader || std::memcmp(file.data(), kMagic, 8) != 0)
    throw CheckpointError(fmt::format("checkpoint {}: not a shearjam checkpoint (refused)", path));
  std::uint32_t version, crc;
  std::uint64_t size;
  std::memcpy(&version, &file[8], 4);
  std::memcpy(&crc, &file[12], 4);
  std::memcpy(&size, &file[16], 8);
  if (version > kCheckpointVersion || version < 2)
    throw CheckpointError(fmt::format("checkpoint {}: format version {}, this shearjam reads "
                                      "versions 2 to {} (refused)",
                                      path, version, kCheckpointVersion));
  if (size != file.size() - kHeader)
    throw CheckpointError(fmt::format("checkpoint {}: truncated or padded ({} payload bytes, "
                                      "header says {}; refused)",
                                      path, file.size() - kHeader, size));
  if (crc_of(file.data() + kHeader, size) != crc)
    throw CheckpointError(fmt::format("checkpoint {}: checksum mismatch, the file is corrupt "
                                      "(refused)",
                                      path));
  return decode(file.data() + kHeader, size, path, version);
}

} // namespace shearjam
