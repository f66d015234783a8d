#include "shearjam/simulation.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "shearjam/atomic_file.hpp"
#include "shearjam/init.hpp"
#include "shearjam/progress.hpp"
#include "shearjam/summary.hpp"
#include "shearjam/timeseries.hpp"

namespace fs = std::filesystem;

namespace shearjam {

std::int64_t steps_for(double strain, double rate, double dt) {
  return std::max<std::int64_t>(1, std::llround(strain / (rate * dt)));
}

System::System(const Config& c, double skin)
    : config(c),
      particles(make_bidisperse(static_cast<std::size_t>(c.system.N), c.system.alpha,
                                c.system.radius_ratio)),
      nlist(skin), heun(c.integrator.dt, c.shear.rate, static_cast<std::size_t>(c.system.N)) {
  box.L = box_length_for(particles, c.system.phi);
  box.gamma = 0.0;
  // Minimum imaging is exact only for separations below L/2.
  const double range = nlist.list_range(particles);
  if (!(range < 0.5 * box.L))
    throw ConfigError(fmt::format(
        "config: system.N = {} is too small for alpha = {} at phi = {}: the box side L = {:.3f} "
        "must exceed twice the interaction range {:.3f} (allowed: larger N or smaller alpha)",
        c.system.N, c.system.alpha, c.system.phi, box.L, range));
  place_random(particles, box, static_cast<std::uint64_t>(c.system.seed), kPlacementGap);
}

void System::advance_sampled(std::int64_t end, std::int64_t every, std::vector<Sample>& out,
                             const std::function<void(const System&)>& on_progress) {
  while (step < end) {
    if (step > 0 && step % every == 0) {
      out.emplace_back();
      advance(&out.back());
    } else {
      advance(nullptr);
    }
    if (on_progress && (step & 1023) == 0) on_progress(*this);
  }
  if (end > 0 && end % every == 0) { // the final configuration is a sample point too
    out.emplace_back();
    heun.sample_only(particles, box, nlist, step, out.back());
  }
}

namespace {

void prepare_out_dir(const fs::path& dir, bool force) {
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir))
      throw ConfigError(fmt::format("--out {}: exists and is not a directory", dir.string()));
    const bool holds_run = fs::exists(dir / "config.toml") || fs::exists(dir / "summary.json");
    if (holds_run && !force)
      throw ConfigError(fmt::format("--out {}: directory already holds a run (use --force to "
                                    "overwrite it)",
                                    dir.string()));
  }
  fs::create_directories(dir);
}

} // namespace

nlohmann::json run(const Config& c, const RunOptions& opt) {
  const fs::path dir = opt.out_dir.empty() ? fs::path(c.output.dir) : fs::path(opt.out_dir);
  System sys(c); // validates geometry before anything touches the disk
  prepare_out_dir(dir, opt.force);
  write_file_atomic((dir / "config.toml").string(), to_toml(c));

  const double rate = c.shear.rate, dt = c.integrator.dt;
  const std::int64_t total = steps_for(c.shear.strain, rate, dt);
  const std::int64_t every = steps_for(c.output.sample_every, rate, dt);
  const double total_strain = static_cast<double>(total) * rate * dt;
  std::vector<Sample> samples;
  samples.reserve(static_cast<std::size_t>(total / every + 1));
  Progress progress(stderr, opt.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  sys.advance_sampled(total, every, samples, [&](const System& s) {
    const Sample* last = samples.empty() ? nullptr : &samples.back();
    const double p = last ? 0.5 * (last->p_el[0] + last->p_el[3] + last->p_dis[0] + last->p_dis[3]) : 0.0;
    progress.update(s.strain(), total_strain, s.step, p);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish(sys.strain(), total_strain, sys.step);

  Performance perf{sys.step, wall, sys.nlist.builds(), 1};
  const double sample_every = static_cast<double>(every) * rate * dt;
  nlohmann::json summary = make_summary(c, samples, sample_every, perf);
  write_timeseries((dir / "timeseries.h5").string(), samples, rate);
  write_configuration((dir / "final.h5").string(), sys.particles, sys.box, sys.strain(),
                      sys.step, c.system.alpha);
  write_file_atomic((dir / "summary.json").string(), summary.dump(2) + "\n");
  return summary;
}

} // namespace shearjam
