#pragma once
// Threads without changing a bit. Work is split into chunks of a fixed size that depends only
// on the problem (never on the thread count), the chunks go to an OpenMP team, and nothing
// is summed in floating point across chunks: per-element loops give the same numbers for any
// split, integer counts are exact, and every force sum keeps the serial pair order
// (forces_threaded.cpp). So a run gives the same bits for every thread count, and resume, the
// sweep tests and the golden summaries hold with threads.
#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace shearjam {

// Threads to use for a request: t >= 1 as given, 0 = every core this process may use.
int resolve_threads(int requested);

// Particles per chunk of the per-particle loops: below this one thread does the whole loop
// (a team costs about a microsecond to wake; a loop over 4096 particles costs a few).
inline constexpr std::size_t kParticleChunk = 4096;

// Calls fn(begin, end) on consecutive chunks of [0, n) of `chunk` elements, on `threads`
// threads (one call over the whole range when threads <= 1 or there is one chunk).
template <class F> void for_chunks(std::size_t n, int threads, std::size_t chunk, F&& fn) {
  const std::size_t nc = chunk == 0 ? 1 : (n + chunk - 1) / chunk;
  if (threads <= 1 || nc <= 1) {
    fn(std::size_t{0}, n);
    return;
  }
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t c = 0; c < nc; ++c) fn(c * chunk, std::min(n, (c + 1) * chunk));
}

// The same for a function returning a count; returns the sum (exact in any order).
template <class F>
std::int64_t count_chunks(std::size_t n, int threads, std::size_t chunk, F&& fn) {
  const std::size_t nc = chunk == 0 ? 1 : (n + chunk - 1) / chunk;
  if (threads <= 1 || nc <= 1) return fn(std::size_t{0}, n);
  std::int64_t total = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : total)
  for (std::size_t c = 0; c < nc; ++c) total += fn(c * chunk, std::min(n, (c + 1) * chunk));
  return total;
}

} // namespace shearjam
