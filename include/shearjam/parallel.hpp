#pragma once
// Threads without changing a bit. Work is split into chunks of a fixed size that depends only
// on the problem (never on the thread count), the chunks go to an OpenMP team, and nothing
// is summed in floating point across chunks: per-element loops give the same numbers for any
// split, integer counts are exact, and every force sum has an order fixed by the list and the
// blocks alone (block_split.hpp, forces_blocks.cpp). So a run gives the same bits for every thread count, and resume, the
// sweep tests and the golden summaries hold with threads.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace shearjam {

// Threads to use for a request: t >= 1 as given, 0 = every core this process may use.
int resolve_threads(int requested);

// Particles per chunk of the per-particle loops and of the force passes.
inline constexpr std::size_t kParticleChunk = 256;
// Below this many particles everything stays on one thread: random starts are numbered along
// rows only from kRowOrderMin = 8192 (init.hpp), and without that order two threads are slower
// than one here (bench: 0.55x for disks at N = 4096).
inline constexpr std::size_t kParallelMin = 8192;

// Which chunk the q-th task is: the two halves of the particle index range interleaved
// (0, h, 1, h+1, ...; h = ceil(nc/2)). A bidisperse system keeps its small particles in the
// first half and its big ones in the second, each numbered by blocks for large N
// (order_by_blocks, reorder.hpp), so a contiguous block of tasks - what a static schedule gives a thread -
// is one region of space with both species. Threads then exchange only their boundaries:
// data written by one core and read by another costs ~0.2 us per cache line on this machine.
inline std::size_t chunk_at(std::size_t q, std::size_t nc) {
  const std::size_t h = (nc + 1) / 2;
  return q % 2 == 0 ? q / 2 : h + q / 2;
}

// A per-particle pass fn(begin, end) over particles [begin, end), by reference: a non-owning
// view of a callable (C++26's std::function_ref, reduced), so that handing a pass to the force
// evaluation (compute_forces_then) allocates nothing. The callable must outlive the view.
class ChunkPass {
public:
  template <class F>
    requires(!std::is_same_v<std::remove_cvref_t<F>, ChunkPass>)
  ChunkPass(F&& fn) // NOLINT: implicit, like std::function_ref
      : obj_(const_cast<void*>(static_cast<const void*>(&fn))),
        call_([](void* o, std::size_t b, std::size_t e) {
          (*static_cast<std::remove_reference_t<F>*>(o))(b, e);
        }) {}
  void operator()(std::size_t b, std::size_t e) const { call_(obj_, b, e); }

private:
  void* obj_;
  void (*call_)(void*, std::size_t, std::size_t);
};

// Calls fn(begin, end) on the chunks of [0, n) of kParticleChunk elements, on `threads`
// threads (one call over the whole range when threads <= 1 or n < kParallelMin).
template <class F> void for_chunks(std::size_t n, int threads, F&& fn) {
  if (threads <= 1 || n < kParallelMin) {
    fn(std::size_t{0}, n);
    return;
  }
  const std::size_t nc = (n + kParticleChunk - 1) / kParticleChunk;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t q = 0; q < nc; ++q) {
    const std::size_t c = chunk_at(q, nc);
    fn(c * kParticleChunk, std::min(n, (c + 1) * kParticleChunk));
  }
}

// The same for a function returning a count; returns the sum (exact in any order).
template <class F> std::int64_t count_chunks(std::size_t n, int threads, F&& fn) {
  if (threads <= 1 || n < kParallelMin) return fn(std::size_t{0}, n);
  const std::size_t nc = (n + kParticleChunk - 1) / kParticleChunk;
  std::int64_t total = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : total)
  for (std::size_t q = 0; q < nc; ++q) {
    const std::size_t c = chunk_at(q, nc);
    total += fn(c * kParticleChunk, std::min(n, (c + 1) * kParticleChunk));
  }
  return total;
}

} // namespace shearjam
