#include "shearjam/run.hpp"

#include "shearjam/parallel.hpp"

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <optional>

#include "shearjam/angle_histogram.hpp"
#include "shearjam/atomic_file.hpp"
#include "shearjam/checkpoint.hpp"
#include "shearjam/dir_lock.hpp"
#include "shearjam/gsd.hpp"
#include "shearjam/progress.hpp"
#include "shearjam/oscillatory.hpp"
#include "shearjam/schedule.hpp"
#include "shearjam/simulation.hpp"
#include "shearjam/summary.hpp"
#include "shearjam/timeseries.hpp"

namespace fs = std::filesystem;

namespace shearjam {
namespace {

// Every file a run writes; --force removes exactly these.
const char* const kRunFiles[] = {"config.toml",    "checkpoint.bin", "checkpoint.bin.prev",
                                 "timeseries.h5",  "trajectory.gsd", "final.gsd",
                                 "summary.json"};

bool holds_run(const fs::path& dir) {
  for (const char* f : kRunFiles)
    if (fs::exists(dir / f)) return true;
  return false;
}

void check_out_dir(const fs::path& dir) {
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw ConfigError(fmt::format("--out {}: exists and is not a directory", dir.string()));
}

// The summary.json of a finished run at `steps`, if there is one.
bool finished_at(const fs::path& dir, std::int64_t steps) {
  std::ifstream in(dir / "summary.json");
  if (!in) return false;
  try {
    const auto j = nlohmann::json::parse(in);
    return j.at("performance").at("steps").get<std::int64_t>() == steps;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

double mean_pressure(const Sample& s) {
  return 0.5 * (s.p_el[0] + s.p_el[3] + s.p_dis[0] + s.p_dis[3]);
}

} // namespace

RunResult run(const Config& c, const RunOptions& opt) {
  const fs::path dir = opt.out_dir.empty() ? fs::path(c.output.dir) : fs::path(opt.out_dir);
  const fs::path ckpt = dir / "checkpoint.bin", traj_path = dir / "trajectory.gsd";
  check_out_dir(dir);
  // One process per run directory: a second run, resume or extension refuses while one is live.
  std::optional<DirLock> lock;
  if (fs::is_directory(dir)) lock.emplace(dir, "run");
  const Schedule sch = schedule_for(c);
  const double rate = sch.rate_scale, dt = c.integrator.dt;
  const std::int64_t total = sch.total, every = sch.every, traj_every = sch.traj_every;

  // Everything is validated before anything on disk changes.
  std::optional<System> sys;
  std::vector<Sample> samples;
  AngleHistogram angles;
  GsdWriter traj;
  double wall_before = 0.0;
  const bool resuming = opt.resume && fs::exists(ckpt);
  if (resuming) {
    RunState st = load_checkpoint(ckpt.string());
    Config old;
    try {
      old = parse_config(st.config_toml, ckpt.string());
    } catch (const ConfigError&) {
      throw CheckpointError(fmt::format("checkpoint {}: holds an unreadable configuration (refused)", ckpt.string()));
    }
    const std::string key = first_difference(c, old);
    if (!key.empty()) {
      const auto a = to_json(c), b = to_json(old);
      const auto dot = key.find('.');
      const auto sec = key.substr(0, dot), name = key.substr(dot + 1);
      throw ConfigError(fmt::format("--resume: {} = {} differs from the checkpointed run's {} "
                                    "(only shear.strain may change; use another --out for a new run)",
                                    key, a[sec][name].dump(), b[sec][name].dump()));
    }
    if (st.step > total && sch.oscillatory())
      throw ConfigError(fmt::format("--resume: shear.cycles = {} is below the {} cycles the run "
                                    "has reached (allowed: shear.cycles >= {})",
                                    c.shear.cycles, st.step / sch.steps_per_cycle,
                                    st.step / sch.steps_per_cycle));
    if (st.step > total)
      throw ConfigError(fmt::format("--resume: shear.strain = {} is below the strain {} the run "
                                    "has reached (allowed: shear.strain >= {})",
                                    c.shear.strain, static_cast<double>(st.step) * rate * dt,
                                    static_cast<double>(st.step) * rate * dt));
    if (st.step == total && finished_at(dir, total)) {
      RunResult r;
      std::ifstream in(dir / "summary.json");
      r.summary = nlohmann::json::parse(in);
      r.already_finished = true;
      return r;
    }
    sys.emplace(c, st);
    samples = std::move(st.samples);
    angles.restore(std::move(st.angles));
    wall_before = st.wall_seconds;
    if (traj_every > 0) {
      if (st.trajectory.file_size > 0) {
        try {
          traj = GsdWriter::resume(traj_path.string(), st.trajectory);
        } catch (const GsdError& e) {
          throw CheckpointError(fmt::format("--resume: {}", e.what()));
        }
      } else {
        traj = GsdWriter::create(traj_path.string());
      }
    }
    write_file_atomic((dir / "config.toml").string(), to_toml(c));
  } else {
    if (opt.resume && fs::exists(dir / "config.toml")) {
      // No checkpoint yet: start over, but only if the directory holds this same run.
      try {
        const Config old = load_config((dir / "config.toml").string());
        const std::string key = first_difference(c, old);
        if (!key.empty())
          throw ConfigError(fmt::format("--resume: --out {} holds another run ({} differs)",
                                        dir.string(), key));
      } catch (const ConfigError& e) {
        if (std::string(e.what()).starts_with("--resume")) throw;
        throw ConfigError(fmt::format("--resume: --out {} holds a config.toml that is not a "
                                      "readable run configuration", dir.string()));
      }
    } else if (holds_run(dir) && !opt.force) {
      throw ConfigError(fmt::format("--out {}: directory already holds a run (use --resume to "
                                    "continue it or --force to replace it)",
                                    dir.string()));
    }
    sys.emplace(c); // placement or init.from: may fail with ConfigError/PlacementError
    fs::create_directories(dir);
    if (!lock) { // a new directory: lock it, then make sure no other run appeared meanwhile
      lock.emplace(dir, "run");
      if (holds_run(dir) && !opt.force)
        throw ConfigError(fmt::format("--out {}: directory already holds a run (use --resume to continue it "
                                      "or --force to replace it)", dir.string()));
    }
    for (const char* f : kRunFiles) fs::remove(dir / f);
    write_file_atomic((dir / "config.toml").string(), to_toml(c));
    if (traj_every > 0) traj = GsdWriter::create(traj_path.string());
  }
  System& s = *sys;
  const int threads = resolve_threads(opt.threads);
  s.set_threads(threads);
  // The loop below changes no particle between steps (it reads them for frames and
  // checkpoints), so each step's list test may take the count of the step before's corrector.
  s.heun.set_carry_count(true);
  samples.reserve(static_cast<std::size_t>(total / every + 1));

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto last_ckpt = t0;
  auto checkpoint = [&] {
    RunState st = s.state();
    st.samples = samples;
    st.trajectory = traj.is_open() ? traj.state() : GsdFileState{};
    st.wall_seconds = wall_before + elapsed();
    st.angles = angles.state();
    save_checkpoint(ckpt.string(), st);
    write_timeseries((dir / "timeseries.h5").string(), samples, rate, &angles, &s.sampler.angle_bins());
    last_ckpt = std::chrono::steady_clock::now();
  };
  if (!resuming) checkpoint(); // from here on --resume always has a starting point

  const double total_strain = static_cast<double>(total) * rate * dt;
  const double total_progress = sch.progress(total, total_strain);
  const std::int64_t step0 = s.step;
  Progress progress(stderr, opt.quiet, sch.progress(s.step, s.strain()));
  if (sch.oscillatory()) progress.set_unit("cycles");
  auto frame_due = [&] {
    return traj_every > 0 && s.step == static_cast<std::int64_t>(traj.state().frames) * traj_every;
  };
  auto sample_due = [&] {
    return s.step > 0 && s.step == static_cast<std::int64_t>(samples.size() + 1) * every;
  };
  // The first step after s.step at which the loop below acts: a frame or a sample due, a
  // progress tick (and checkpoint test) at a multiple of 256, or the end.
  auto next_event = [&] {
    std::int64_t e = std::min(total, (s.step | 255) + 1);
    if (traj_every > 0)
      e = std::min(e, static_cast<std::int64_t>(traj.state().frames) * traj_every);
    e = std::min(e, static_cast<std::int64_t>(samples.size() + 1) * every);
    return std::max(e, s.step + 1);
  };
  while (s.step < total) {
    if (opt.stop && *opt.stop) {
      checkpoint();
      throw Interrupted(fmt::format("stopped by a signal at step {}, strain {:.6f}; checkpoint "
                                    "written, continue with --resume",
                                    s.step, s.strain()),
                        s.step, s.strain());
    }
    if (frame_due()) traj.append(make_frame(s.particles, s.box, static_cast<std::uint64_t>(s.step), s.strain()));
    if (sample_due()) {
      samples.emplace_back();
      s.advance(&samples.back());
      if (sch.averaged(samples.size() - 1, samples.back().strain))
        angles.add(s.sampler.histogram());
    } else {
      // the unsampled steps up to the next frame, sample, progress tick (a multiple of 256) or
      // the end in one call, which applies the disks' common turn once (the same bits)
      s.advance_unsampled(next_event() - s.step, opt.stop);
    }
    if ((s.step & 255) == 0) {
      progress.update(sch.progress(s.step, s.strain()), total_progress, s.step - step0,
                      samples.empty() ? 0.0 : mean_pressure(samples.back()));
      const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_ckpt).count();
      if (since >= c.output.checkpoint_every) checkpoint();
    }
  }
  // The final configuration is a sample point and a trajectory frame too when due.
  if (sample_due()) {
    samples.emplace_back();
    s.sample_now(samples.back());
    if (sch.averaged(samples.size() - 1, samples.back().strain))
        angles.add(s.sampler.histogram());
  }
  if (frame_due()) traj.append(make_frame(s.particles, s.box, static_cast<std::uint64_t>(s.step), s.strain()));
  progress.finish(sch.progress(s.step, s.strain()), total_progress, s.step - step0);
  checkpoint();
  traj.close();

  const double wall = wall_before + elapsed();
  Performance perf{s.step, wall, s.nlist.builds(), threads};
  const double sample_every = static_cast<double>(every) * rate * dt;
  RunResult r;
  r.summary = make_summary(c, samples, sample_every, perf, angles, s.sampler.angle_bins());
  if (sch.oscillatory()) add_oscillatory_summary(c, sch, samples, r.summary);
  write_gsd_snapshot((dir / "final.gsd").string(),
                     make_frame(s.particles, s.box, static_cast<std::uint64_t>(s.step), s.strain()));
  write_file_atomic((dir / "summary.json").string(), r.summary.dump(2) + "\n");
  return r;
}

} // namespace shearjam
