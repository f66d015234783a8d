// What the machine allows, independent of shearjam's kernels: the floors behind the README's
// statement of which speed targets this machine cannot reach (docs/performance.md).
//   BM_Clock            the clock the core runs at (a chain of one-cycle integer additions).
//   BM_ForkJoin/T       one for_chunks region over kParallelMin elements with a near-empty
//                       body on T threads: the cost of a fork, a static split and the join.
//   BM_Barrier          one `omp barrier` of two threads inside an open region.
//   BM_LineHandoff      two threads passing one written cache line back and forth: the time
//                       for one handoff (what a thread pays to read data the other just wrote).
//   BM_Triad/KiB        a[i] = b[i] + s c[i] over three arrays of KiB in total on one core:
//                       bytes moved per second, from L1-resident sizes to main memory.
#include <atomic>
#include <benchmark/benchmark.h>
#include <omp.h>
#include <vector>

#include "shearjam/parallel.hpp"

using namespace shearjam;

namespace {

// The core's clock while it runs: a chain of dependent integer additions, one cycle each on
// every x86-64 core (the VM reports only the nominal frequency and has no cycle counter).
void BM_Clock(benchmark::State& state) {
  constexpr long kAdds = 1 << 20;
  long x = 0;
  for (auto _ : state) {
    for (long k = 0; k < kAdds; k += 8) {
      asm volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
                   "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
                   : "+r"(x));
    }
  }
  benchmark::DoNotOptimize(x);
  // 10^9 additions per second (printed "Gadd=3.2/s": the clock is 3.2 GHz)
  state.counters["Gadd"] = benchmark::Counter(static_cast<double>(state.iterations()) * kAdds * 1e-9,
                                              benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Clock)->Unit(benchmark::kMicrosecond);

void BM_ForkJoin(benchmark::State& state) {
  const int T = static_cast<int>(state.range(0));
  std::vector<double> a(kParallelMin, 1.0);
  for (auto _ : state) {
    for_chunks(a.size(), T, [&](std::size_t b, std::size_t e) {
      a[b] += 1.0; // one touch per chunk: the region's cost, not its work
      a[e - 1] += 1.0;
    });
    benchmark::DoNotOptimize(a.data());
  }
  state.counters["threads"] = T;
}
BENCHMARK(BM_ForkJoin)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// One barrier inside a region that stays open (what each `omp for` of a region ends with).
void BM_Barrier(benchmark::State& state) {
  constexpr int kBarriers = 10000;
  for (auto _ : state) {
#pragma omp parallel num_threads(2)
    for (int k = 0; k < kBarriers; ++k) {
#pragma omp barrier
    }
  }
  // seconds per barrier (printed with an SI prefix: 1.4u = 1.4 us)
  state.counters["per_barrier"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kBarriers,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Barrier)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

void BM_LineHandoff(benchmark::State& state) {
  constexpr long kRounds = 20000;
  alignas(64) std::atomic<long> turn{0};
  for (auto _ : state) {
    turn.store(0);
#pragma omp parallel num_threads(2)
    {
      const long me = omp_get_thread_num();
      for (long k = me; k < 2 * kRounds; k += 2) { // thread 0 takes the even turns, 1 the odd
        while (turn.load(std::memory_order_acquire) != k) {
        }
        turn.store(k + 1, std::memory_order_release);
      }
    }
  }
  // per handoff: one write by one core, then its read (and the next write) by the other
  state.SetItemsProcessed(state.iterations() * 2 * kRounds);
  state.counters["per_handoff"] = benchmark::Counter(
      static_cast<double>(state.iterations() * 2 * kRounds),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LineHandoff)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

void BM_Triad(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0)) * 1024 / (3 * sizeof(double));
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  double* __restrict pa = a.data();
  const double* __restrict pb = b.data(), * __restrict pc = c.data();
  const double s = 1.0000001;
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::DoNotOptimize(pa);
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * 3 * n * sizeof(double)));
}
BENCHMARK(BM_Triad)->RangeMultiplier(8)->Range(32, 256 * 1024)->Unit(benchmark::kMicrosecond);

} // namespace
