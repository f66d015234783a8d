// Whole-run throughput: Heun steps per second of the step loop `shearjam run` executes
// (System::advance), from pre-sheared steady-state configurations, over N x alpha x threads x
// rate. Medians of repeats. Prints the README's performance table (markdown) and writes every
// measurement as JSON.
//
// Starting configurations (never a random start):
//  - alpha = 4, phi = 0.905: the committed study's final states at rate 1e-4 (studies/alpha4,
//    N = 256 and 1024: steady state after strain 30+).
//  - other shapes: sheared here from the random start (rate 1e-3 to strain 1, then 1e-4 to
//    strain 0.2) and cached in the cache directory.
//  - N > 1024: k x k periodic copies of the N = 1024 state (an exact Lees-Edwards tiling: copy
//    (m, n) sits at (x + m L + n gamma L, y + n L) in the box of side k L with the same
//    offset), numbered as a long run of that size keeps its particles: shuffled within each
//    species below kRowOrderMin, by blocks above (order_by_blocks; System renumbers every 4th
//    rebuild, reorder.hpp), so the benchmark pays the memory traffic a real run pays.
//    --order rows measures the rows order of 0.2.6-0.3.4, --order shuffled the scrambled
//    numbering (docs/performance.md).
// Beside each two-thread row: two independent one-thread runs side by side (side_by_side), the
// speed-up this machine gives perfectly parallel work with the same code. After the table: one
// thread pinned to each CPU in turn (disks, N = 16384), how unequal the cores are (--per-cpu:
// that alone); --N with a size outside the table (256 or 1024 k^2) measures that size alone;
// --threads T keeps the rows of T threads only; --phi PHI puts every shape at that packing
// fraction, sheared here from its random start (0.05: about 0.1 listed pairs per particle, so a
// step costs its per-particle passes and the list alone: what the passes cost as N grows,
// docs/performance.md, session 17). --blocks B (N below kReorderMin = 8192, B a multiple of 512)
// numbers each start by tiles of B / 2 per species and evaluates its forces by blocks of B on
// every thread count, which the default does only from 16384 particles: what two threads could
// give a small system (docs/performance.md, session 29).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <pthread.h>
#include <random>
#include <sched.h>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "shearjam/block_split.hpp"
#include "shearjam/gsd.hpp"
#include "shearjam/init.hpp"
#include "shearjam/parallel.hpp"
#include "shearjam/reorder.hpp"
#include "shearjam/simulation.hpp"

using namespace shearjam;
namespace fs = std::filesystem;

namespace {

struct Shape {
  const char* name;
  double alpha, phi;
  const char* study_n256; // committed steady states (relative to the source tree), or null
  const char* study_n1024;
};

const Shape kShapes[] = {
    {"disks", 0.0, 0.84, nullptr, nullptr},
    {"rods", 4.0, 0.905, "studies/alpha4/runs/phi=0.9050/rate=0.0001/seed=1/final.gsd",
     "studies/alpha4/runs-n1024/phi=0.9050/rate=0.0001/seed=1/final.gsd"},
    {"alpha0.01", 0.01, 0.85, nullptr, nullptr},
    {"alpha1", 1.0, 0.88, nullptr, nullptr},
};

Config config_for(const Shape& s, long N, double rate, const std::string& from) {
  Config c;
  c.system.N = N;
  c.system.alpha = s.alpha;
  c.system.phi = s.phi;
  c.shear.rate = rate;
  c.init.from = from;
  return c;
}

void save(const System& s, const std::string& path) {
  write_gsd_snapshot(path, make_frame(s.particles, s.box, 0, 0.0));
}

// A steady state of N in {256, 1024}: the study's, else sheared here once and cached.
std::string base_state(const Shape& s, long N, const fs::path& src, const fs::path& cache) {
  const char* study = N == 256 ? s.study_n256 : s.study_n1024;
  if (study && fs::exists(src / study)) return (src / study).string();
  const fs::path f = cache / fmt::format("{}-phi{}-N{}.gsd", s.name, s.phi, N);
  if (fs::exists(f)) return f.string();
  std::fprintf(stderr, "bench: shearing %s N = %ld from its random start (cached in %s)\n", s.name,
               N, f.c_str());
  Config c = config_for(s, N, 1e-3, "");
  System a(c);
  for (std::int64_t k = 0, n = steps_for(1.0, 1e-3, c.integrator.dt); k < n; ++k)
    a.advance(nullptr);
  save(a, f.string() + ".tmp");
  System b(config_for(s, N, 1e-4, f.string() + ".tmp"));
  for (std::int64_t k = 0, n = steps_for(0.2, 1e-4, c.integrator.dt); k < n; ++k)
    b.advance(nullptr);
  save(b, f.string());
  fs::remove(f.string() + ".tmp");
  return f.string();
}

// k x k Lees-Edwards copies of a frame, each species shuffled (seeded: the same every time),
// then, from kRowOrderMin particles, numbered by `order`: "blocks" (order_by_blocks: the order a
// random start has and a long run keeps, System renumbering, reorder.hpp; the default), "rows"
// (order_by_rows across the whole box, the order of 0.2.6-0.3.4) or "shuffled" (left shuffled:
// the order a long run without renumbering drifts towards).
std::string tiled(const std::string& base, int k, const fs::path& cache, const std::string& tag,
                  const Shape& shape, const std::string& order) {
  const fs::path f = cache / fmt::format("{}-x{}-v3-{}.gsd", tag, k, order);
  if (fs::exists(f)) return f.string();
  const GsdFrame b = read_gsd_frame(base);
  const std::size_t n0 = b.x.size(), half = n0 / 2;
  GsdFrame t = b;
  const Box big = Box::square(b.L * k, b.gamma);
  t.L = t.Ly = big.Lx;
  const std::size_t n = n0 * static_cast<std::size_t>(k * k);
  t.x.assign(n, 0.0), t.y.assign(n, 0.0), t.theta.assign(n, 0.0), t.type.assign(n, 0);
  std::vector<std::size_t> slot_small(n / 2), slot_big(n / 2);
  for (std::size_t i = 0; i < n / 2; ++i) slot_small[i] = i, slot_big[i] = n / 2 + i;
  std::mt19937_64 rng(12345);
  std::shuffle(slot_small.begin(), slot_small.end(), rng);
  std::shuffle(slot_big.begin(), slot_big.end(), rng);
  std::size_t ns = 0, nb = 0;
  for (int m = 0; m < k; ++m)
    for (int q = 0; q < k; ++q)
      for (std::size_t i = 0; i < n0; ++i) {
        const std::size_t j = i < half ? slot_small[ns++] : slot_big[nb++];
        double x = b.x[i] + m * b.L + q * b.gamma * b.L, y = b.y[i] + q * b.L;
        big.wrap(x, y);
        t.x[j] = x, t.y[j] = y, t.theta[j] = b.theta[i], t.type[j] = b.type[i];
      }
  if (static_cast<std::int64_t>(n) >= kRowOrderMin) {
    Particles p = make_bidisperse(n, shape.alpha, 1.4);
    p.x.assign(t.x.begin(), t.x.end());
    p.y.assign(t.y.begin(), t.y.end());
    p.theta.assign(t.theta.begin(), t.theta.end());
    const double h = NeighborList(default_skin(shape.alpha)).list_range(p);
    if (order == "blocks") order_by_blocks(p, h, kBlockParticles / 2);
    if (order == "rows") order_by_rows(p, h);
    t.x.assign(p.x.begin(), p.x.end());
    t.y.assign(p.y.begin(), p.y.end());
    t.theta.assign(p.theta.begin(), p.theta.end());
  }
  write_gsd_snapshot(f.string(), t);
  return f.string();
}

// The side k of the k x k tiling of the N = 1024 state that gives N particles (k^2 1024 >= N).
int tiles_for(long N) {
  int k = 1;
  while (1024L * k * k < N) ++k;
  return k;
}

// The starting configuration of shape s at N: the steady state of 256 or 1024, or its tiling.
std::string start_state(const Shape& s, long N, const fs::path& src, const fs::path& cache,
                        const std::string& order) {
  const std::string base = base_state(s, N == 256 ? 256 : 1024, src, cache);
  if (N <= 1024) return base;
  return tiled(base, tiles_for(N), cache, fmt::format("{}-phi{}-N1024", s.name, s.phi), s, order);
}

double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

struct Result {
  double steps_per_s, ns_per_particle_step, pairs_per_particle, steps_per_rebuild,
      bytes_per_particle;
  std::int64_t steps_timed, rebuilds; // over the timed stretches
  // "> steps" when the timed stretches saw no rebuild (large N: a few hundred steps)
  std::string rebuild_text() const {
    return rebuilds > 0 ? fmt::format("{:.0f}", steps_per_rebuild)
                        : fmt::format("> {}", steps_timed);
  }
};

std::size_t g_blocks = 0; // --blocks B (0: the default evaluation)

// Steps per second of System::advance: warm-up, then `repeats` timed stretches of at least
// min_seconds; the median.
Result measure(const Config& c, int threads, int repeats, double min_seconds) {
  const double rss0 = resident_bytes();
  System s(c);
  s.set_threads(threads);
  if (g_blocks > 0) { // (no renumbering below kReorderMin: the tiles stay through the run)
    order_by_blocks(s.particles, s.nlist.list_range(s.particles), g_blocks / 2);
    s.nlist.invalidate();
    s.heun.set_blocks(0, g_blocks);
  }
  s.heun.set_carry_count(true); // as shearjam run steps
  for (int k = 0; k < 200; ++k) s.advance(nullptr);
  const double rss1 = resident_bytes();
  std::vector<double> rates;
  const auto builds0 = s.nlist.builds();
  std::int64_t steps_total = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    std::int64_t steps = 0;
    double dt = 0.0;
    do {
      s.advance_unsampled(64); // as shearjam run steps between its events (at most 256)
      steps += 64;
      dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } while (dt < min_seconds);
    rates.push_back(static_cast<double>(steps) / dt);
    steps_total += steps;
  }
  std::sort(rates.begin(), rates.end());
  const double med = rates[rates.size() / 2];
  const double N = static_cast<double>(c.system.N);
  const double rebuilds = static_cast<double>(s.nlist.builds() - builds0);
  return {med,
          1e9 / (med * N),
          static_cast<double>(s.nlist.pairs()) / N,
          static_cast<double>(steps_total) / std::max(1.0, rebuilds),
          (rss1 - rss0) / N,
          steps_total,
          static_cast<std::int64_t>(rebuilds)};
}

// What this machine allows two threads: two independent one-thread runs of the same system at
// the same time, each in its own std::thread (no sharing, no synchronisation), their steps per
// second summed. The ratio of that sum to one run alone is the two-thread speed-up of perfectly
// parallel work with this code: below 2 it measures the machine (the two vCPUs' unequal
// throughput, the shared L3). A ceiling for one run split in two while one system fits in the
// shared cache; above that, two runs move twice the memory traffic of one split run.
double side_by_side(const Config& c, int repeats, double min_seconds) {
  double rate[2] = {0.0, 0.0};
  std::thread other([&] { rate[1] = measure(c, 1, repeats, min_seconds).steps_per_s; });
  rate[0] = measure(c, 1, repeats, min_seconds).steps_per_s;
  other.join();
  return rate[0] + rate[1];
}

// One-thread runs of c pinned to each CPU this process may use, in turn (a thread of its own per
// CPU, pthread_setaffinity_np): how unequal the cores are. A VM's vCPUs can differ by tens of
// percent; a two-thread run, whose threads share every step's work, then waits for the slower.
std::vector<std::pair<int, Result>> per_cpu(const Config& c, int repeats, double min_seconds) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return {};
  std::vector<std::pair<int, Result>> out;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &allowed)) continue;
    Result r{};
    bool pinned = false;
    std::thread t([&] {
      cpu_set_t one;
      CPU_ZERO(&one);
      CPU_SET(cpu, &one);
      pinned = pthread_setaffinity_np(pthread_self(), sizeof one, &one) == 0;
      if (pinned) r = measure(c, 1, repeats, min_seconds);
    });
    t.join();
    if (pinned) out.emplace_back(cpu, r);
  }
  return out;
}

// The per-CPU rows (disks, N = 16384, the size where two threads share one cache's worth of
// state) and what they bound: perfectly balanced threads without synchronisation give at most
// 1 + slowest/fastest against one thread on the fastest CPU; two equal halves give
// 2 slowest/fastest.
void print_per_cpu(const Shape& s, long N, const fs::path& src, const fs::path& cache,
                   const std::string& order, int repeats, double min_s, nlohmann::json& out) {
  const Config c = config_for(s, N, 1e-4, start_state(s, N, src, cache, order));
  const auto rows = per_cpu(c, repeats, min_s);
  if (rows.size() < 2) return;
  double lo = rows[0].second.steps_per_s, hi = lo;
  std::printf(
      "\nOne thread pinned to each CPU in turn (%s, alpha %g, phi %g, N = %ld, rate 1e-4):\n\n"
      "| CPU | Heun steps/s | ns per particle-step |\n|---|---|---|\n",
      s.name, s.alpha, s.phi, N);
  for (const auto& [cpu, r] : rows) {
    std::printf("| %d | %.0f | %.1f |\n", cpu, r.steps_per_s, r.ns_per_particle_step);
    lo = std::min(lo, r.steps_per_s), hi = std::max(hi, r.steps_per_s);
    out.push_back({{"system", s.name},
                   {"alpha", s.alpha},
                   {"phi", s.phi},
                   {"N", N},
                   {"threads", 1},
                   {"rate", 1e-4},
                   {"cpu", cpu},
                   {"steps_per_second", r.steps_per_s},
                   {"ns_per_particle_step", r.ns_per_particle_step},
                   {"repeats", repeats}});
  }
  std::printf("\nSlowest/fastest %.2f: against one thread on the fastest CPU, two threads can give "
              "at most %.2fx perfectly balanced and %.2fx in two equal halves, before any "
              "synchronisation.\n",
              lo / hi, 1.0 + lo / hi, 2.0 * lo / hi);
}

} // namespace

int main(int argc, char** argv) {
  bool quick = false, cpus_only = false;
  std::string json_out = "bench-runs.json", only_shape, order = "blocks";
  long only_n = 0;
  double phi = 0.0;
  int only_threads = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--per-cpu")
      cpus_only = true;
    else if (a == "--json" && i + 1 < argc)
      json_out = argv[++i];
    else if (a == "--shape" && i + 1 < argc)
      only_shape = argv[++i];
    else if (a == "--N" && i + 1 < argc)
      only_n = std::atol(argv[++i]);
    else if (a == "--threads" && i + 1 < argc && std::atoi(argv[i + 1]) > 0)
      only_threads = std::atoi(argv[++i]);
    else if (a == "--phi" && i + 1 < argc && std::atof(argv[i + 1]) > 0.0 &&
             std::atof(argv[i + 1]) < 1.0)
      phi = std::atof(argv[++i]);
    else if (a == "--order" && i + 1 < argc &&
             (std::string(argv[i + 1]) == "blocks" || std::string(argv[i + 1]) == "rows" ||
              std::string(argv[i + 1]) == "shuffled"))
      order = argv[++i];
    else if (a == "--blocks" && i + 1 < argc && std::atol(argv[i + 1]) > 0 &&
             std::atol(argv[i + 1]) % 512 == 0)
      g_blocks = static_cast<std::size_t>(std::atol(argv[++i]));
    else {
      std::fprintf(stderr,
                   "usage: shearjam_bench_runs [--quick] [--per-cpu] [--json FILE] [--shape NAME] "
                   "[--N N] [--threads T] [--phi PHI in (0, 1)] [--order blocks|rows|shuffled] "
                   "[--blocks B, a multiple of 512, with --N below 8192]\n");
      return 2;
    }
  }
  if (g_blocks > 0 && (only_n <= 0 || only_n >= kReorderMin)) {
    std::fprintf(stderr, "bench: --blocks needs --N below %lld (got %ld)\n",
                 static_cast<long long>(kReorderMin), only_n);
    return 2;
  }
  const fs::path src = SHEARJAM_SOURCE_DIR, cache = "bench-cache";
  fs::create_directories(cache);
  const int repeats = quick ? 1 : 3, cores = resolve_threads(0);
  const double min_s = quick ? 0.3 : 1.0;
  const std::vector<long> sizes = quick ? std::vector<long>{1024, 16384}
                                        : std::vector<long>{256, 1024, 4096, 16384, 65536, 262144};
  struct Row {
    const Shape* shape;
    long N;
    int threads;
    double rate;
  };
  // --phi: every shape at that packing fraction, sheared here from its random start (e.g. 0.05:
  // nearly no pairs, so a step costs its per-particle passes and the list alone)
  std::vector<Shape> shapes(std::begin(kShapes), std::end(kShapes));
  if (phi > 0.0)
    for (Shape& s : shapes) s.phi = phi, s.study_n256 = s.study_n1024 = nullptr;
  std::vector<Row> rows;
  // --N outside the table's sizes (256 or 1024 k^2, e.g. 25600: the scaling between the table's
  // rows) measures that size alone
  std::vector<long> table_sizes = sizes;
  if (only_n > 0 && std::find(sizes.begin(), sizes.end(), only_n) == sizes.end()) {
    const long k = tiles_for(only_n);
    if (only_n != 256 && only_n != 1024L * k * k) {
      std::fprintf(stderr, "bench: --N must be 256 or 1024 k^2 (got %ld)\n", only_n);
      return 2;
    }
    table_sizes = {only_n};
  }
  for (const Shape* s : {&shapes[0], &shapes[1]})
    for (long N : table_sizes)
      for (int t : {1, 2})
        if (t <= cores || t == 1) rows.push_back({s, N, t, 1e-4});
  for (const Shape& s : shapes)
    for (int t : {1, 2}) {
      if (s.alpha == 0.0 || s.alpha == 4.0)
        rows.push_back({&s, 1024, t, 1e-6});
      else
        rows.push_back({&s, 1024, t, 1e-4});
    }
  nlohmann::json out = nlohmann::json::array();
  if (g_blocks > 0 && !cpus_only)
    std::printf("Forces by blocks of %zu particles on every thread count (--blocks):\n\n",
                g_blocks);
  if (!cpus_only)
    std::printf("| system | N | threads | rate | Heun steps/s | ns per particle-step | speed-up "
                "| two runs side by side | pairs/particle | steps/rebuild |\n"
                "|---|---|---|---|---|---|---|---|---|---|\n");
  double serial = 0.0;
  for (const Row& r : cpus_only ? std::vector<Row>{} : rows) {
    // --shape / --N: one family of rows only (A/B of one size, profiles)
    if ((!only_shape.empty() && only_shape != r.shape->name) || (only_n > 0 && only_n != r.N) ||
        (only_threads > 0 && only_threads != r.threads))
      continue;
    const Config c =
        config_for(*r.shape, r.N, r.rate, start_state(*r.shape, r.N, src, cache, order));
    const Result m = measure(c, r.threads, repeats, min_s);
    if (r.threads == 1) serial = m.steps_per_s;
    // the ceiling beside each two-thread row, measured right after it
    const double pair = r.threads == 2 ? side_by_side(c, repeats, min_s) : 0.0;
    std::printf("| %s (alpha %g, phi %g) | %ld | %d | %g | %.0f | %.1f | %s | %s | %.2f | %s |\n",
                r.shape->name, r.shape->alpha, r.shape->phi, r.N, r.threads, r.rate, m.steps_per_s,
                m.ns_per_particle_step,
                r.threads == 1 ? "1" : fmt::format("{:.2f}", m.steps_per_s / serial).c_str(),
                r.threads == 2 ? fmt::format("{:.2f}", pair / serial).c_str() : "",
                m.pairs_per_particle, m.rebuild_text().c_str());
    std::fflush(stdout);
    out.push_back({{"system", r.shape->name},
                   {"alpha", r.shape->alpha},
                   {"phi", r.shape->phi},
                   {"N", r.N},
                   {"threads", r.threads},
                   {"rate", r.rate},
                   {"steps_per_second", m.steps_per_s},
                   {"ns_per_particle_step", m.ns_per_particle_step},
                   {"pairs_per_particle", m.pairs_per_particle},
                   {"steps_per_rebuild",
                    m.rebuilds > 0 ? nlohmann::json(m.steps_per_rebuild) : nlohmann::json(nullptr)},
                   {"steps_timed", m.steps_timed},
                   {"rebuilds_timed", m.rebuilds},
                   {"bytes_per_particle", m.bytes_per_particle},
                   {"side_by_side_steps_per_second",
                    r.threads == 2 ? nlohmann::json(pair) : nlohmann::json(nullptr)},
                   {"repeats", repeats}});
  }
  // (--per-cpu: this section alone)
  if ((cpus_only || (only_shape.empty() && only_n == 0)) && cores >= 2)
    print_per_cpu(shapes[0], 16384, src, cache, order, repeats, min_s, out);
  std::ofstream(json_out) << out.dump(1) << "\n";
  return 0;
}
