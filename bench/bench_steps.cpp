// Whole Heun steps per second (the figure users care about). Each benchmark warms the system
// up from its random start first (20000 steps = strain 0.04 at rate 1e-4), so the contact
// network is the sheared one, not the initial overlaps.
#include <benchmark/benchmark.h>

#include "bench_system.hpp"

using namespace shearjam;

namespace {

void run_steps(benchmark::State& state, double alpha, double phi, double skin) {
  const long N = state.range(0);
  System s = bench::warmed_system(N, alpha, phi, 20000, skin);
  s.heun.set_carry_count(true); // as shearjam run steps
  const auto builds0 = s.nlist.builds();
  for (auto _ : state) s.advance(nullptr);
  state.SetItemsProcessed(state.iterations());
  Sample last; // one sampled step after the timing: the forces-only steps count no contacts
  s.advance(&last);
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate);
  state.counters["ns/particle-step"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(N),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["pairs/particle"] = static_cast<double>(s.nlist.pairs()) / static_cast<double>(N);
  state.counters["contacts/particle"] =
      0.5 * (last.contacts[0] + last.contacts[1] + last.contacts[2]); // touching pairs / N
  state.counters["steps/rebuild"] =
      static_cast<double>(state.iterations()) /
      std::max<double>(1.0, static_cast<double>(s.nlist.builds() - builds0));
}

void BM_StepDisks(benchmark::State& st) { run_steps(st, 0.0, 0.84, kAutoSkin); }
void BM_StepRods(benchmark::State& st) { run_steps(st, 4.0, 0.90, kAutoSkin); }

// Skin scan at N = 1024 (skin in units of 0.01 as the second argument).
void BM_SkinDisks(benchmark::State& st) { run_steps(st, 0.0, 0.84, 0.01 * st.range(1)); }
void BM_SkinRods(benchmark::State& st) { run_steps(st, 4.0, 0.90, 0.01 * st.range(1)); }

} // namespace

BENCHMARK(BM_StepDisks)->Arg(1024)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_StepRods)->Arg(1024)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_StepDisks)->Name("Scaling/Disks")->RangeMultiplier(4)->Range(256, 16384)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_StepRods)->Name("Scaling/Rods")->RangeMultiplier(4)->Range(256, 16384)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_SkinDisks)->Name("Skin/Disks")->ArgsProduct({{1024}, {10, 20, 30, 50, 80}})->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_SkinRods)->Name("Skin/Rods")->ArgsProduct({{1024}, {10, 20, 30, 50, 80}})->Unit(benchmark::kMicrosecond)->MinTime(1.0);
