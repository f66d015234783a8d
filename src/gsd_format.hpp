#pragma once
// The GSD file layer (glotzerlab/gsd, doc/specification.rst, version 2.0) as used by gsd.cpp
// (writer) and gsd_reader.cpp: constants, the header and index-entry records, the chunk
// names shearjam writes, and positioned I/O that retries short transfers. Private to src/.
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <string>
#include <unistd.h>
#include <vector>
#include <zlib.h>

#include "shearjam/gsd.hpp"

namespace shearjam::gsd_format {

constexpr std::uint64_t kMagic = 0x65DF65DF65DF65DFull;
constexpr std::uint32_t kGsdVersion = 2u << 16;           // file layer 2.0
constexpr std::uint32_t kSchemaVersion = (1u << 16) | 4u; // hoomd schema 1.4
constexpr std::uint64_t kHeaderSize = 256, kEntrySize = 32, kNameSegment = 64;
constexpr std::uint64_t kInitialIndexEntries = 256;

// gsd type ids (file-layer.rst)
enum : std::uint8_t { U8 = 1, U32 = 3, U64 = 4, I8 = 5, F32 = 9, F64 = 10 };
inline std::size_t type_size(std::uint8_t t) {
  switch (t) {
  case 1: case 5: return 1;
  case 2: case 6: return 2;
  case 3: case 7: case 9: return 4;
  case 4: case 8: case 10: return 8;
  default: return 0;
  }
}

// Chunk names, sorted; a name's id is its position (index entries are sorted by frame, id).
inline const std::vector<std::string>& names() {
  static const std::vector<std::string> n = {
      "configuration/box",        "configuration/dimensions", "configuration/step",
      "log/particles/shearjam/theta", "log/particles/shearjam/x", "log/particles/shearjam/y",
      "log/shearjam/L",           "log/shearjam/crc32",       "log/shearjam/lees_edwards_offset",
      "log/shearjam/strain",
      "particles/N",              "particles/orientation",    "particles/position",
      "particles/type_shapes",    "particles/typeid",         "particles/types"};
  return n;
}
// CRC-32 (zlib) of the exact state in log/: the bytes of x, y, theta, then L, offset, strain.
inline std::uint32_t log_crc(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>& theta, double L, double gamma, double strain) {
  uLong c = crc32(0L, Z_NULL, 0);
  for (const auto* v : {&x, &y, &theta})
    c = crc32(c, reinterpret_cast<const Bytef*>(v->data()), static_cast<uInt>(v->size() * sizeof(double)));
  const double tail[3] = {L, gamma, strain};
  c = crc32(c, reinterpret_cast<const Bytef*>(tail), sizeof tail);
  return static_cast<std::uint32_t>(c);
}

enum Id : std::uint16_t {
  BOX, DIM, STEP, LTHETA, LX, LY, LL, LCRC, LGAMMA, LSTRAIN, PN, ORIENT, POS, SHAPES, TYPEID, TYPES,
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

[[noreturn]] inline void io_fail(const std::string& what, const std::string& path) {
  throw GsdError(fmt::format("{} {}: {}", what, path, std::strerror(errno)));
}

inline void pwrite_all(int fd, const void* buf, std::size_t n, std::uint64_t off, const std::string& path) {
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

inline void pread_all(int fd, void* buf, std::size_t n, std::uint64_t off, const std::string& path) {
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

inline void sync(int fd, const std::string& path) {
  if (::fsync(fd) != 0) io_fail("cannot fsync", path);
}

} // namespace shearjam::gsd_format
