#pragma once
// Progress reporting for long runs: a live line on a terminal, plain log lines otherwise.
#include <chrono>
#include <cstdio>
#include <string>

namespace shearjam {

class Progress {
public:
  // out: the stream to report on (stderr by default); quiet suppresses everything;
  // start_strain: where this process took the run up (rates and ETA count from there).
  explicit Progress(std::FILE* out = stderr, bool quiet = false, double start_strain = 0.0);
  // Called often; prints at most every 0.5 s (terminal) or 30 s (log). steps_done counts the
  // steps of this process.
  void update(double strain, double total, long long steps_done, double pressure);
  void finish(double strain, double total, long long steps_done);
  // What the progress counts ("strain" unless set; "cycles" for oscillatory shear).
  void set_unit(const char* unit) { unit_ = unit; }

private:
  void emit(const std::string& text);
  std::FILE* out_;
  bool quiet_, tty_, broken_ = false;
  double start_;
  const char* unit_ = "strain";
  std::chrono::steady_clock::time_point t0_, last_;
};

} // namespace shearjam
