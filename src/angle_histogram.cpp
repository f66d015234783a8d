#include "shearjam/angle_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "shearjam/statistics.hpp"

namespace shearjam {

void AngleHistogram::add(const std::vector<double>& h) {
  if (width_ == 0) width_ = h.size();
  if (counts_.empty() || counts_.back() == chunk_len_) {
    if (counts_.size() == kMaxChunks) { // merge adjacent pairs, double the chunk length
      const std::size_t half = kMaxChunks / 2;
      for (std::size_t c = 0; c < half; ++c) {
        for (std::size_t k = 0; k < width_; ++k)
          sums_[c * width_ + k] = sums_[2 * c * width_ + k] + sums_[(2 * c + 1) * width_ + k];
        counts_[c] = counts_[2 * c] + counts_[2 * c + 1];
      }
      sums_.resize(half * width_);
      counts_.resize(half);
      chunk_len_ *= 2;
    }
    counts_.push_back(0);
    sums_.resize(sums_.size() + width_, 0.0);
  }
  double* last = &sums_[(counts_.size() - 1) * width_];
  for (std::size_t k = 0; k < width_; ++k) last[k] += h[k];
  ++counts_.back();
  ++samples_;
}

void AngleHistogram::restore(State s) {
  width_ = s.width;
  chunk_len_ = s.chunk_len;
  samples_ = s.samples;
  sums_ = std::move(s.sums);
  counts_ = std::move(s.counts);
}

AngleHistogram::Result AngleHistogram::result(const AngleBins& bins) const {
  const std::size_t nb = bins.size();
  Result r;
  for (int sp = 0; sp < 3; ++sp) {
    for (auto* v : {&r.P[sp], &r.P_err[sp], &r.R[sp], &r.R_err[sp], &r.F[sp]}) v->assign(nb, std::nan(""));
  }
  if (samples_ == 0 || width_ != 4 * nb) return r;
  // Chunk means of the full chunks (equal weights) as the series for the jackknife.
  std::vector<std::size_t> full;
  for (std::size_t c = 0; c < counts_.size(); ++c)
    if (counts_[c] == chunk_len_) full.push_back(c);
  const auto& ue = bins.u_edges();
  // series(species, P or F, bin) over full chunks; species 2 = both
  auto series = [&](int sp, int which, std::size_t b) {
    std::vector<double> v(full.size());
    for (std::size_t q = 0; q < full.size(); ++q) {
      const double* s = &sums_[full[q] * width_];
      const double inv = 1.0 / static_cast<double>(counts_[full[q]]);
      const double small = s[which * nb + b], big = s[(2 + which) * nb + b];
      v[q] = (sp == 0 ? small : sp == 1 ? big : small + big) * inv;
    }
    return v;
  };
  auto totals = [&](int sp, int which) {
    std::vector<double> v(full.size(), 0.0);
    for (std::size_t b = 0; b < nb; ++b) {
      const auto s = series(sp, which, b);
      for (std::size_t q = 0; q < v.size(); ++q) v[q] += s[q];
    }
    return v;
  };
  for (int sp = 0; sp < 3; ++sp) {
    const auto WP = totals(sp, 0), WF = totals(sp, 1);
    // One block size for the species: the largest plateau block among its totals.
    const ErrorEstimate ep = blocked_mean(WP), ef = blocked_mean(WF);
    const std::size_t bs = std::max<std::size_t>(1, std::max(ep.block_size, ef.block_size));
    r.converged = r.converged || (ep.converged && ef.converged);
    for (std::size_t b = 0; b < nb; ++b) {
      const auto wp = series(sp, 0, b), wf = series(sp, 1, b);
      const double two_du = 2.0 * (ue[b + 1] - ue[b]);
      const std::vector<std::span<const double>> in = {wp, WP, wf, WF};
      const ErrorEstimate P = jackknife(in, bs, [&](const std::vector<double>& m) { return m[0] / m[1] / two_du; });
      const ErrorEstimate R = jackknife(in, bs, [&](const std::vector<double>& m) { return (m[2] / m[3]) / (m[0] / m[1]); });
      const ErrorEstimate F = jackknife(in, bs, [&](const std::vector<double>& m) { return m[2] / m[3] / two_du; });
      r.P[sp][b] = P.mean;
      r.P_err[sp][b] = P.err;
      r.R[sp][b] = R.mean;
      r.R_err[sp][b] = R.err;
      r.F[sp][b] = F.mean;
    }
  }
  const std::size_t hb = bins.half_pi_bin();
  r.R_half_pi = r.R[2][hb];
  r.R_half_pi_err = r.R_err[2][hb];
  return r;
}

} // namespace shearjam
