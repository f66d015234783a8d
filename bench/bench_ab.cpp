// Paired A/B of two starting configurations of the same system (e.g. two numberings, written by
// shearjam_bench_runs into its bench-cache): two Systems advanced in alternating chunks of
// steps in one process, A then B, then B then A (ABBA), so that the VM's drift over seconds
// falls on both alike. Prints the median and mean over rounds of time(A) / time(B) per chunk
// (> 1: B is faster) and each side's median ns per particle-step. Pin it (taskset -c 1).
//   shearjam_bench_ab A.gsd B.gsd N ALPHA PHI [ROUNDS (16)] [STEPS per chunk] [THREADS (1)]
//                     [two-evaluations-A | fresh-count-A | arrays-A | no-ring-A |
//                      turn-each-step-A | one-level-A | no-move-bound-A]
// Both step as shearjam run does (Heun::set_carry_count, System::advance_unsampled), unless:
// two-evaluations-A: A's steps run their two evaluations one after the other, B's in one sweep
// (Heun::set_one_sweep; one thread by blocks only), the same bits: pass the same state twice.
// fresh-count-A: A's list test counts in a pass of its own at the start of every step, B's
// takes the count of its corrector (the same bits: pass the same state twice).
// arrays-A: A's per-particle passes read R, a, 1/A, I and e from their arrays, B's by type
// (Heun::set_species_tables; the same bits: pass the same state twice).
// no-ring-A: A's one-sweep steps keep the blocks' forces in the arrays of N, B's in in-flight
// scratch (Heun::set_force_ring; the same bits: pass the same state twice).
// turn-each-step-A: A advances step by step (System::advance), B as shearjam run does
// (System::advance_unsampled: the disks' common turn once per call; the same bits).
// one-level-A: A's neighbour list has one level (margin 0), B's two (the default margin: the
// forces read only the active pairs; the same bits).
// no-move-bound-A: A's predictor always counts, B's skips the count where the move bound
// proves it 0 (Heun::set_move_bound; the same bits: pass the same state twice).
// STEPS defaults to 2e7 / N (about half a second of disks). Rate 1e-4, the rest the defaults
// of shearjam run; 100 warm-up steps each.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_system.hpp"
#include "shearjam/simulation.hpp"

using namespace shearjam;
using shearjam::bench::config_from;
using shearjam::bench::median;

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: shearjam_bench_ab A.gsd B.gsd N ALPHA PHI [ROUNDS] [STEPS] "
                         "[THREADS] [two-evaluations-A | fresh-count-A | arrays-A | no-ring-A | "
                         "turn-each-step-A | one-level-A | no-move-bound-A]\n");
    return 2;
  }
  const long N = std::atol(argv[3]);
  const double alpha = std::atof(argv[4]), phi = std::atof(argv[5]);
  const int rounds = argc > 6 ? std::atoi(argv[6]) : 16;
  const long steps = argc > 7 ? std::atol(argv[7]) : std::max(16L, 20000000L / std::max(1L, N));
  const int threads = argc > 8 ? std::atoi(argv[8]) : 1;
  const std::string mode = argc > 9 ? argv[9] : "";
  const bool two_a = mode == "two-evaluations-A", fresh_a = mode == "fresh-count-A",
             arrays_a = mode == "arrays-A", no_ring_a = mode == "no-ring-A",
             each_a = mode == "turn-each-step-A", one_level_a = mode == "one-level-A",
             no_bound_a = mode == "no-move-bound-A";
  if (argc > 9 && !two_a && !fresh_a && !arrays_a && !no_ring_a && !each_a && !one_level_a &&
      !no_bound_a) {
    std::fprintf(stderr, "bench_ab: the 9th argument must be two-evaluations-A, fresh-count-A, "
                         "arrays-A, no-ring-A, turn-each-step-A, one-level-A or "
                         "no-move-bound-A\n");
    return 2;
  }
  if (N < 1 || rounds < 1 || steps < 1 || threads < 1) {
    std::fprintf(stderr, "bench_ab: N, ROUNDS, STEPS and THREADS must be >= 1\n");
    return 2;
  }
  System a(config_from(argv[1], N, alpha, phi)), b(config_from(argv[2], N, alpha, phi));
  System* s[2] = {&a, &b};
  for (System* x : s) x->heun.set_carry_count(true); // as shearjam run steps
  if (two_a) a.heun.set_one_sweep(false);
  if (no_ring_a) a.heun.set_force_ring(false);
  if (fresh_a) a.heun.set_carry_count(false);
  if (arrays_a) a.heun.set_species_tables(false);
  if (no_bound_a) a.heun.set_move_bound(false);
  if (one_level_a) a.nlist = NeighborList(a.nlist.skin(), 0.0); // (built at the first step)
  for (System* x : s) {
    x->set_threads(threads);
    for (int k = 0; k < 100; ++k) x->advance(nullptr);
  }
  std::vector<double> ratio, ns[2];
  for (int r = 0; r < rounds; ++r) {
    double t[2];
    for (int k = 0; k < 2; ++k) {
      const int v = r % 2 == 0 ? k : 1 - k; // ABBA
      const auto t0 = std::chrono::steady_clock::now();
      if (v == 0 && each_a)
        for (long q = 0; q < steps; ++q) s[v]->advance(nullptr);
      else
        s[v]->advance_unsampled(steps); // as shearjam run steps
      t[v] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ns[v].push_back(1e9 * t[v] / (static_cast<double>(steps) * static_cast<double>(N)));
    }
    ratio.push_back(t[0] / t[1]);
  }
  double mean = 0.0;
  for (double x : ratio) mean += x / static_cast<double>(ratio.size());
  const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
  std::printf("N %ld alpha %g, %d thread(s): ns per particle-step A %.2f, B %.2f; time A / time B "
              "median %.3f, mean %.3f, range %.3f-%.3f (%d rounds of %ld steps)\n",
              N, alpha, threads, median(ns[0]), median(ns[1]), median(ratio), mean, *lo, *hi,
              rounds, steps);
  std::printf("counts skipped by the move bound, predictor's / corrector's: A %llu / %llu, B %llu "
              "/ %llu\n",
              static_cast<unsigned long long>(a.heun.counts_skipped()),
              static_cast<unsigned long long>(a.heun.corrector_counts_skipped()),
              static_cast<unsigned long long>(b.heun.counts_skipped()),
              static_cast<unsigned long long>(b.heun.corrector_counts_skipped()));
  return 0;
}
