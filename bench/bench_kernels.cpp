// Kernel micro-benchmarks: the pair force and one full force evaluation.
#include <benchmark/benchmark.h>
#include <cmath>
#include <vector>

#include "bench_system.hpp"
#include "shearjam/contact.hpp"
#include "shearjam/random.hpp"

using namespace shearjam;

namespace {

void BM_PairForceRods(benchmark::State& state) {
  // Random overlapping rod pairs (alpha = 4, R = 0.5), cycled.
  Rng rng(7);
  struct P {
    Vec2 d, ui, uj;
  };
  std::vector<P> pairs(4096);
  for (auto& p : pairs) {
    const double a = 2.0 * M_PI * rng.uniform(), b = M_PI * rng.uniform(), c = M_PI * rng.uniform();
    const double r = 3.0 * rng.uniform();
    p = {{r * std::cos(a), r * std::sin(a)}, {std::cos(b), std::sin(b)}, {std::cos(c), std::sin(c)}};
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const P& p = pairs[k++ & 4095];
    benchmark::DoNotOptimize(pair_force(p.d, p.ui, 2.0, 0.5, p.uj, 2.0, 0.5));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PairForceRods);

void force_eval(benchmark::State& state, double alpha, double phi, bool sampled) {
  System s = bench::warmed_system(1024, alpha, phi, 20000);
  ForceField f;
  f.resize(s.particles.size());
  ForceTotals tot;
  for (auto _ : state) {
    compute_forces(s.particles, s.box, s.nlist, f, tot, sampled);
    benchmark::DoNotOptimize(tot.energy);
  }
  state.counters["pairs"] = static_cast<double>(s.nlist.pairs());
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s.nlist.pairs()));
}
// Sampled evaluations (forces + stress, energy, contacts: the scalar loops) and forces-only
// evaluations (the blocked kernels used for nearly every evaluation of a run).
void BM_ForceEvalDisks(benchmark::State& st) { force_eval(st, 0.0, 0.84, true); }
void BM_ForceEvalRods(benchmark::State& st) { force_eval(st, 4.0, 0.90, true); }
void BM_ForcesOnlyDisks(benchmark::State& st) { force_eval(st, 0.0, 0.84, false); }
void BM_ForcesOnlyRods(benchmark::State& st) { force_eval(st, 4.0, 0.90, false); }
BENCHMARK(BM_ForceEvalDisks)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForceEvalRods)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForcesOnlyDisks)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_ForcesOnlyRods)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// The forces-only evaluation at N (first argument) on T threads (second), rods: from
// kParallelMin particles by blocks (forces_blocks.cpp) of the third argument's particles
// (0: kBlockParticles), on every T; below, the serial fused loop.
void BM_ForcesThreads(benchmark::State& state) {
  const long N = state.range(0);
  System s = bench::warmed_system(N, 4.0, 0.90, 2000);
  ForceField f;
  f.resize(s.particles.size());
  f.threads = static_cast<int>(state.range(1));
  if (state.range(2) > 0) f.block_particles = static_cast<std::size_t>(state.range(2));
  ForceTotals tot;
  for (auto _ : state) {
    compute_forces(s.particles, s.box, s.nlist, f, tot, false);
    benchmark::DoNotOptimize(f.fx.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s.nlist.pairs()));
}
// (N, threads, particles per block: 0 = the default kBlockParticles)
BENCHMARK(BM_ForcesThreads)
    ->Args({1024, 1, 0})
    ->Args({1024, 2, 0})
    ->Args({16384, 1, 0})
    ->Args({16384, 1, 16384}) // one block: the serial loop
    ->Args({16384, 2, 0})
    ->Args({16384, 2, 2048})
    ->Args({16384, 2, 4096})->Unit(benchmark::kMicrosecond)->MinTime(1.0);

} // namespace
