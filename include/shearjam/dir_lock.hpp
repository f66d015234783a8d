#pragma once
// One writer per output directory: an advisory lock (flock) on DIR/.shearjam.lock, held for the
// life of the process and released by the kernel when it ends — a killed run never leaves a
// stale lock. The file names the holder (host and pid) for the message of the one refused.
#include <filesystem>
#include <string>

namespace shearjam {

class DirLock {
public:
  // Locks the existing directory dir for `what` ("run", "sweep", "analyze"); throws ConfigError
  // (exit status 2) naming the live holder when another process has it.
  DirLock(const std::filesystem::path& dir, const std::string& what);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

private:
  int fd_ = -1;
};

} // namespace shearjam
