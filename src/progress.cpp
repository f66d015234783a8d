#include "shearjam/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

namespace shearjam {

Progress::Progress(std::FILE* out, bool quiet, double start_strain)
    : out_(out), quiet_(quiet), tty_(::isatty(::fileno(out)) != 0), start_(start_strain),
      t0_(std::chrono::steady_clock::now()), last_(t0_) {}

namespace {
std::string hms(double s) {
  if (!(s >= 0) || s > 1e9) return "--:--:--";
  const long t = static_cast<long>(s);
  return fmt::format("{:02d}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60);
}
} // namespace

// A progress line that cannot be written (terminal closed, reader of a pipe gone: EPIPE with
// SIGPIPE ignored) is dropped, and so is every later one: a run never stops for its output.
void Progress::emit(const std::string& text) {
  if (broken_) return;
  if (std::fputs(text.c_str(), out_) < 0 || std::fflush(out_) != 0) {
    broken_ = true;
    std::clearerr(out_);
  }
}

void Progress::update(double strain, double total, long long steps, double pressure) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.5 : 30.0)) return;
  last_ = now;
  const double el = std::chrono::duration<double>(now - t0_).count();
  const double sps = el > 0 ? static_cast<double>(steps) / el : 0.0;
  const double done = strain - start_;
  const double eta = done > 0 ? el * (total - strain) / done : -1.0;
  const auto line =
      fmt::format("{} {:.4f} / {:.4f} ({:5.1f}%)  {:.0f} steps/s  ETA {}  p = {:.4e}",
                  unit_, strain, total, 100.0 * strain / total, sps, hms(eta), pressure);
  emit(tty_ ? fmt::format("\r{}\x1b[K", line) : line + "\n");
}

void Progress::finish(double strain, double total, long long steps) {
  if (quiet_) return;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  emit(fmt::format("{}done: {} {:.4f} / {:.4f}, {} steps in {:.1f} s ({:.0f} steps/s)\n",
                   tty_ ? "\r\x1b[K" : "", unit_, strain, total, steps, el,
                   el > 0 ? static_cast<double>(steps) / el : 0.0));
}

} // namespace shearjam
