#include "shearjam/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace shearjam {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Upper 99% quantile of chi-square with k degrees of freedom (Wilson-Hilferty; within 1% of
// the exact value for k >= 1, which is ample for a pass/fail test).
double chi2_q99(double k) {
  const double z = 2.3263478740408408; // standard normal 99% quantile
  const double h = 2.0 / (9.0 * k);
  const double c = 1.0 - h + z * std::sqrt(h);
  return k * c * c * c;
}

struct LevelStats {
  std::size_t n;
  double var;   // variance of the block means (1/n normalisation)
  double gamma; // lag-1 autocovariance of the block means
};

std::vector<LevelStats> level_stats(std::span<const double> x, std::vector<double>& work) {
  std::vector<LevelStats> out;
  // Keep the last samples when a level has odd length: the end of a run is the most
  // equilibrated part.
  work.assign(x.begin(), x.end());
  while (work.size() >= 2) {
    const std::size_t n = work.size();
    const double mean = std::accumulate(work.begin(), work.end(), 0.0) / static_cast<double>(n);
    double var = 0.0, gam = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = work[i] - mean;
      var += d * d;
      if (i + 1 < n) gam += d * (work[i + 1] - mean);
    }
    out.push_back({n, var / static_cast<double>(n), gam / static_cast<double>(n)});
    const std::size_t off = n % 2;
    std::vector<double> next(n / 2);
    for (std::size_t i = 0; i < n / 2; ++i) next[i] = 0.5 * (work[off + 2 * i] + work[off + 2 * i + 1]);
    work.swap(next);
  }
  return out;
}

std::vector<BlockLevel> levels_from(const std::vector<LevelStats>& st) {
  std::vector<BlockLevel> out;
  std::size_t bs = 1;
  for (const auto& s : st) {
    const double nb = static_cast<double>(s.n);
    const double sem = std::sqrt(s.var / (nb - 1.0));
    out.push_back({bs, s.n, sem, sem / std::sqrt(2.0 * (nb - 1.0))});
    bs *= 2;
  }
  return out;
}

} // namespace

std::vector<BlockLevel> blocking_levels(std::span<const double> x) {
  std::vector<double> work;
  return levels_from(level_stats(x, work));
}

ErrorEstimate blocked_mean(std::span<const double> x) {
  ErrorEstimate e;
  if (x.empty()) {
    e.mean = e.err = kNaN;
    return e;
  }
  e.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  if (x.size() < 2) {
    e.err = kNaN;
    e.blocks = x.size();
    return e;
  }
  std::vector<double> work;
  const auto st = level_stats(x, work);
  const auto lv = levels_from(st);
  // Jonsson's statistic M_k = sum_{j >= k} n_j (gamma_j / var_j)^2 ~ chi2(levels - k) when the
  // blocks from level k on are independent. Levels with fewer than kMinBlocks blocks are too
  // noisy to use either way.
  std::size_t usable = 0;
  while (usable < st.size() && st[usable].n >= kMinBlocks) ++usable;
  if (usable == 0) usable = 1;
  std::vector<double> t(usable);
  for (std::size_t j = 0; j < usable; ++j) {
    const double rho = st[j].var > 0.0 ? st[j].gamma / st[j].var : 0.0;
    t[j] = static_cast<double>(st[j].n) * rho * rho;
  }
  auto report = [&](std::size_t level, bool converged) {
    e.err = lv[level].sem;
    e.block_size = lv[level].block_size;
    e.blocks = lv[level].blocks;
    e.converged = converged;
    return e;
  };
  for (std::size_t k = 0; k < usable; ++k) {
    double m = 0.0;
    for (std::size_t j = k; j < usable; ++j) m += t[j];
    if (m >= chi2_q99(static_cast<double>(usable - k))) continue;
    // The test has little power at the coarsest levels (few blocks), where correlations
    // spanning whole strain units show up. Be conservative: report the largest estimate over
    // the accepted level and every coarser usable one, so a still-rising curve is not cut short.
    std::size_t best = k;
    for (std::size_t j = k + 1; j < usable; ++j)
      if (lv[j].sem > lv[best].sem) best = j;
    return report(best, usable - k >= 2); // a plateau needs a coarser level to agree
  }
  return report(usable - 1, false);
}

ErrorEstimate jackknife(const std::vector<std::span<const double>>& series, std::size_t block_size,
                        const std::function<double(const std::vector<double>&)>& f) {
  ErrorEstimate e;
  const std::size_t m = series.size();
  const std::size_t n = m ? series[0].size() : 0;
  std::vector<double> means(m);
  for (std::size_t k = 0; k < m; ++k)
    means[k] = n ? std::accumulate(series[k].begin(), series[k].end(), 0.0) / static_cast<double>(n)
                 : kNaN;
  e.mean = f(means);
  block_size = std::max<std::size_t>(block_size, 1);
  const std::size_t nb = n / block_size;
  e.block_size = block_size;
  e.blocks = nb;
  if (nb < 2) {
    e.err = kNaN;
    return e;
  }
  // Use the last nb * block_size samples (as the blocking analysis keeps the end of the run).
  const std::size_t off = n - nb * block_size;
  std::vector<std::vector<double>> bsum(m, std::vector<double>(nb, 0.0));
  std::vector<double> total(m, 0.0);
  for (std::size_t k = 0; k < m; ++k)
    for (std::size_t b = 0; b < nb; ++b) {
      for (std::size_t i = 0; i < block_size; ++i) bsum[k][b] += series[k][off + b * block_size + i];
      total[k] += bsum[k][b];
    }
  std::vector<double> loo(m), vals(nb);
  const double cnt = static_cast<double>((nb - 1) * block_size);
  for (std::size_t b = 0; b < nb; ++b) {
    for (std::size_t k = 0; k < m; ++k) loo[k] = (total[k] - bsum[k][b]) / cnt;
    vals[b] = f(loo);
  }
  const double vm = std::accumulate(vals.begin(), vals.end(), 0.0) / static_cast<double>(nb);
  double var = 0.0;
  for (double v : vals) var += (v - vm) * (v - vm);
  e.err = std::sqrt(var * static_cast<double>(nb - 1) / static_cast<double>(nb));
  e.converged = true;
  return e;
}

} // namespace shearjam
