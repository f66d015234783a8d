#include "shearjam/dir_lock.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <string>
#include <sys/file.h>
#include <unistd.h>

#include "shearjam/config.hpp"

namespace shearjam {

DirLock::DirLock(const std::filesystem::path& dir, const std::string& what) {
  const std::string path = (dir / ".shearjam.lock").string();
  // O_CLOEXEC: the children of a sweep must not inherit (and so keep) the sweep's lock
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format("cannot open {}: {}", path, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    char holder[256] = {0};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (e != EWOULDBLOCK)
      throw std::runtime_error(fmt::format("cannot lock {}: {}", path, std::strerror(e)));
    std::string who(holder, n > 0 ? static_cast<std::size_t>(n) : 0);
    while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
    throw ConfigError(
        fmt::format("{}: another shearjam process is writing there ({}); refused, nothing "
                    "changed (wait for it, or stop it: it checkpoints on SIGTERM)",
                    dir.string(), who.empty() ? "unknown holder" : who));
  }
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  const std::string me = fmt::format("{} on host {}, pid {}\n", what, host, ::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t w = ::pwrite(fd_, me.data(), me.size(), 0);
    (void)w; // the name of the holder is a courtesy; the lock itself is what counts
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_); // releases the lock
}

} // namespace shearjam
