#pragma once
// Steady-state accumulation of the per-sample contact-angle histograms (contacts.hpp) with
// bounded memory: samples are summed into at most kMaxChunks chunks of equal length; when the
// chunks are full, adjacent pairs merge and the chunk length doubles (blocking on the fly).
// Chunks of K samples are blocks for the error analysis, so K must stay below the correlation
// time: with samples every 0.01 strain, 1024 chunks keep K <= 16 up to strain 160.
#include <cstdint>
#include <vector>

#include "shearjam/contacts.hpp"

namespace shearjam {

class AngleHistogram {
public:
  static constexpr std::size_t kMaxChunks = 1024;

  AngleHistogram() = default;
  explicit AngleHistogram(std::size_t width) : width_(width) {}
  void add(const std::vector<double>& h);
  std::uint64_t samples() const { return samples_; }

  // Results for the bins of `bins`: P (Eq. 38) and R (Eq. 45) with errors, for small (0),
  // big (1) and both (2) species, plus F(theta) Lp / F_total (Eq. 43-44).
  struct Result {
    std::vector<double> P[3], P_err[3], R[3], R_err[3], F[3];
    double R_half_pi = 0, R_half_pi_err = 0;
    bool converged = false;
  };
  Result result(const AngleBins& bins) const;

  // Checkpoint state.
  struct State {
    std::uint64_t width = 0, chunk_len = 1, samples = 0;
    std::vector<double> sums;           // chunks x width
    std::vector<std::uint64_t> counts;  // samples in each chunk
  };
  State state() const { return {width_, chunk_len_, samples_, sums_, counts_}; }
  void restore(State s);

private:
  std::size_t width_ = 0;
  std::uint64_t chunk_len_ = 1, samples_ = 0;
  std::vector<double> sums_;
  std::vector<std::uint64_t> counts_;
};

} // namespace shearjam
