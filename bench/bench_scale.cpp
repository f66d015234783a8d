// Target 3 of issue 12 measured in one process. Systems of different N are advanced in turn,
// each for a chunk of about SECONDS, in the order 1..K and then K..1 (ABBA), so that the VM's
// drift over seconds falls on all of them alike. Each one's ns per particle-step is divided by
// the first's in the same round; the median of that ratio over ROUNDS is what "per-particle cost
// within 1.3x" compares (scripts/bench.sh: N = 256, 4096, 65536, 262144).
//
// A spec FILE:N:stream[:W] emulates a step whose every temporary stays in cache. After each step
// of that System (N particles, its state in L2) the chunk streams N particles' worth of a pool
// of STREAM_N particles' minimal data, moving on at each step: positions read and written, the
// list's reference positions and 20 B of list read (rods: the angle and its reference too), 60
// B per disk, 76 B per rod. W > 0 adds W arrays of doubles, each read and written (16 B of
// traffic per particle). The streaming does not overlap the arithmetic, so this is an upper
// estimate of such a step's cost at N = STREAM_N (docs/performance.md, session 18).
// Pin it (taskset -c 1).
//   shearjam_bench_scale ALPHA PHI ROUNDS SECONDS STREAM_N FILE:N[:stream[:W]] ...
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench_system.hpp"
#include "shearjam/simulation.hpp"

using namespace shearjam;
using shearjam::bench::config_from;
using shearjam::bench::median;

namespace {

// The minimal per-particle data of a step: x, y (and theta) read and written, their references
// and 20 B of list read. Bytes per particle: 60 for disks, 76 for rods.
struct Pool {
  std::vector<double> x, y, t, xr, yr, tr;
  std::vector<std::int32_t> list;         // 5 per particle
  std::vector<std::vector<double>> extra; // arrays read and written besides, each 16 B/particle
  std::size_t n = 0, at = 0;
  bool rods = false;
  double sink = 0.0;

  Pool(std::size_t n_, bool rods_, int width) : n(n_), rods(rods_) {
    extra.assign(static_cast<std::size_t>(width), std::vector<double>(n, 0.5));
    x.assign(n, 1.0), y.assign(n, 2.0), xr.assign(n, 1.5), yr.assign(n, 2.5);
    if (rods) t.assign(n, 0.1), tr.assign(n, 0.2);
    list.assign(5 * n, 1);
  }
  // count particles from `at` on (wrapping at n), as one pass of contiguous ranges
  void stream(std::size_t count, double eps) {
    double s = 0.0;
    for (std::size_t left = count, i0 = at; left > 0;) {
      const std::size_t i1 = std::min(n, i0 + left);
      for (std::size_t i = i0; i < i1; ++i) {
        const std::int32_t* l = &list[5 * i];
        s += xr[i] + yr[i] + static_cast<double>(l[0] + l[1] + l[2] + l[3] + l[4]);
        x[i] += eps, y[i] += eps;
        if (rods) s += tr[i], t[i] += eps;
      }
      for (auto& w : extra)
        for (std::size_t i = i0; i < i1; ++i) w[i] += eps;
      left -= i1 - i0, i0 = i1 == n ? 0 : i1;
    }
    at = (at + count) % n;
    sink += s;
  }
};

struct Entry {
  std::unique_ptr<System> sys;
  std::unique_ptr<Pool> pool;
  long N = 0;
  long steps = 1;
  std::vector<double> ns, ratio;
};

} // namespace

int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr, "usage: shearjam_bench_scale ALPHA PHI ROUNDS SECONDS STREAM_N "
                         "FILE:N[:stream[:W]] ...\n");
    return 2;
  }
  const double alpha = std::atof(argv[1]), phi = std::atof(argv[2]);
  const int rounds = std::atoi(argv[3]);
  const double seconds = std::atof(argv[4]);
  const long stream_n = std::atol(argv[5]);
  if (rounds < 1 || !(seconds > 0.0) || stream_n < 1) {
    std::fprintf(stderr, "bench_scale: ROUNDS and STREAM_N must be >= 1, SECONDS > 0\n");
    return 2;
  }
  const double eps = 1e-300 * static_cast<double>(argc); // not foldable
  std::vector<Entry> e;
  for (int a = 6; a < argc; ++a) {
    const std::string spec = argv[a];
    const auto c1 = spec.find(':'), c2 = spec.find(':', c1 + 1);
    Entry x;
    x.N = c1 == std::string::npos ? 0 : std::atol(spec.substr(c1 + 1, c2 - c1 - 1).c_str());
    if (x.N < 1) {
      std::fprintf(stderr, "bench_scale: '%s' is not FILE:N with N >= 1\n", spec.c_str());
      return 2;
    }
    x.sys = std::make_unique<System>(config_from(spec.substr(0, c1), x.N, alpha, phi));
    x.sys->heun.set_carry_count(true); // as shearjam run steps
    if (c2 != std::string::npos)
      x.pool = std::make_unique<Pool>(static_cast<std::size_t>(stream_n), alpha > 0.0,
                                      spec.size() > c2 + 8 ? std::atoi(spec.c_str() + c2 + 8) : 0);
    for (int k = 0; k < 100; ++k) x.sys->advance(nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 20; ++k) x.sys->advance(nullptr);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    x.steps = std::max(1L, static_cast<long>(seconds * 20.0 / t));
    e.push_back(std::move(x));
  }
  for (int r = 0; r < rounds; ++r) {
    std::vector<double> ns(e.size());
    for (std::size_t q = 0; q < e.size(); ++q) {
      const std::size_t v = r % 2 == 0 ? q : e.size() - 1 - q;
      Entry& x = e[v];
      const auto t0 = std::chrono::steady_clock::now();
      if (!x.pool) x.sys->advance_unsampled(x.steps); // as shearjam run steps
      for (long k = 0; x.pool && k < x.steps; ++k) {
        x.sys->advance(nullptr);
        x.pool->stream(static_cast<std::size_t>(x.N), eps);
      }
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ns[v] = 1e9 * t / (static_cast<double>(x.steps) * static_cast<double>(x.N));
    }
    for (std::size_t v = 0; v < e.size(); ++v)
      e[v].ns.push_back(ns[v]), e[v].ratio.push_back(ns[v] / ns[0]);
  }
  double sink = 0.0;
  for (const Entry& x : e) {
    if (x.pool) sink += x.pool->sink;
    const auto [lo, hi] = std::minmax_element(x.ratio.begin(), x.ratio.end());
    const std::string what =
        x.pool
            ? " + stream" + (x.pool->extra.empty() ? std::string()
                                                   : " W " + std::to_string(x.pool->extra.size()))
            : "";
    std::printf("N %7ld%-14s: ns per particle-step median %.2f (min %.2f); / first: median %.3f, "
                "range %.3f-%.3f\n",
                x.N, what.c_str(), median(x.ns), *std::min_element(x.ns.begin(), x.ns.end()),
                median(x.ratio), *lo, *hi);
  }
  std::printf("alpha %g, %d rounds of about %g s per system%s\n", alpha, rounds, seconds,
              sink == 0.5 ? " " : ""); // (the pools' sums used, so that their loops stay)
  return 0;
}
