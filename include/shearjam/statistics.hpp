#pragma once
// Error bars for time averages of correlated series.
//
// Blocking (Flyvbjerg & Petersen 1989): the series is repeatedly halved by averaging adjacent
// pairs; the naive standard error of the mean grows with the block size until blocks are longer
// than the correlation time, then plateaus. The plateau level is chosen automatically with the
// test of Jonsson (Phys. Rev. E 98, 043304, 2018): the smallest level k from which on the
// lag-1 autocorrelations of all coarser levels are consistent with zero (chi-square at 99%);
// the error reported is the largest estimate over that level and all coarser ones with at least
// kMinBlocks blocks (the test has little power where blocks are few).
// When no level passes (the run is shorter than a few correlation times) the result is flagged
// not converged and the largest-block estimate with at least kMinBlocks blocks is reported.
#include <functional>
#include <span>
#include <vector>

namespace shearjam {

struct BlockLevel {
  std::size_t block_size; // samples per block
  std::size_t blocks;     // number of blocks
  double sem;             // naive standard error of the mean at this level
  double sem_err;         // its statistical uncertainty, sem / sqrt(2 (blocks - 1))
};

struct ErrorEstimate {
  double mean = 0.0;
  double err = 0.0;
  std::size_t block_size = 1; // chosen block size (samples)
  std::size_t blocks = 0;     // number of blocks at that size
  bool converged = false;     // a plateau was found
};

inline constexpr std::size_t kMinBlocks = 8;

// All blocking levels of x with at least 2 blocks.
std::vector<BlockLevel> blocking_levels(std::span<const double> x);

// Mean of x with its blocking error. An empty series gives NaN; one sample gives err = NaN.
ErrorEstimate blocked_mean(std::span<const double> x);

// Jackknife over contiguous blocks of block_size samples: the estimate of f(means of the
// series) and its error. All series must have the same length. f receives the means.
ErrorEstimate jackknife(const std::vector<std::span<const double>>& series,
                        std::size_t block_size,
                        const std::function<double(const std::vector<double>&)>& f);

} // namespace shearjam
