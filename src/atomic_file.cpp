#include "shearjam/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

namespace shearjam {
namespace {

[[noreturn]] void sys_fail(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}

void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) sys_fail("cannot open", path);
  if (::fsync(fd) != 0) {
    ::close(fd);
    sys_fail("cannot fsync", path);
  }
  ::close(fd);
}

std::string tmp_name(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

void commit(const std::string& tmp, const std::string& path) {
  fsync_path(tmp, false);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    errno = e;
    sys_fail("cannot rename into", path);
  }
  auto dir = std::filesystem::path(path).parent_path();
  fsync_path(dir.empty() ? "." : dir.string(), true);
}

} // namespace

void write_file_atomic(const std::string& path, const std::string& bytes) {
  replace_file_atomic(path, [&](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) sys_fail("cannot create", tmp);
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
      const ssize_t w = ::write(fd, p, left);
      if (w < 0) {
        if (errno == EINTR) continue;
        ::close(fd);
        sys_fail("cannot write", tmp);
      }
      p += w;
      left -= static_cast<std::size_t>(w);
    }
    if (::close(fd) != 0) sys_fail("cannot close", tmp);
  });
}

void replace_file_atomic(const std::string& path,
                         const std::function<void(const std::string&)>& writer) {
  const std::string tmp = tmp_name(path);
  try {
    writer(tmp);
    commit(tmp, path);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

} // namespace shearjam
