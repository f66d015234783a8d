#pragma once
// Progress reporting for long runs: a live line on a terminal, plain log lines otherwise.
#include <chrono>
#include <cstdio>

namespace shearjam {

class Progress {
public:
  // out: the stream to report on (stderr by default); quiet suppresses everything.
  explicit Progress(std::FILE* out = stderr, bool quiet = false);
  // Called often; prints at most every 0.5 s (terminal) or 30 s (log).
  void update(double strain, double total, long long steps_done, double pressure);
  void finish(double strain, double total, long long steps_done);

private:
  std::FILE* out_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point t0_, last_;
};

} // namespace shearjam
