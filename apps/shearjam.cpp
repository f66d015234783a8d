// shearjam command-line interface.
// Exit status: 0 success (or nothing left to do), 1 other failure (I/O), 2 bad input (config,
// options, an unusable checkpoint or init file), 3 numerical blow-up, 4 stopped by SIGINT or
// SIGTERM after writing a checkpoint (continue with --resume).
#include <CLI/CLI.hpp>
#include <csignal>
#include <unistd.h>
#include <cstdio>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "render_command.hpp"
#include "sweep_command.hpp"
#include "say.hpp"
#include <thread>
#include "shearjam/analysis/analyze.hpp"
#include "shearjam/checkpoint.hpp"
#include "shearjam/config.hpp"
#include "shearjam/gsd.hpp"
#include "shearjam/init.hpp"
#include "shearjam/integrator.hpp"
#include "shearjam/jam.hpp"
#include "shearjam/run.hpp"
#include "shearjam/version.hpp"

namespace {

using shearjam_cli::say;

// Set by SIGINT/SIGTERM/SIGHUP; the run polls it every step (the only process-wide state, as a
// signal handler can do nothing else safely).
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

// A message after a live progress line starts on a line of its own; elsewhere (logs, pipes)
// it is exactly one line.
const char* line_break() { return ::isatty(2) ? "\n" : ""; }

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr); // terminal closed, ssh dropped: checkpoint like SIGTERM
  ::signal(SIGPIPE, SIG_IGN);      // a closed pipe makes writes fail with EPIPE instead of killing
}

void print_table(const nlohmann::json& s) {
  const auto& o = s["observables"];
  fmt::print("{:<18} {:>14} {:>12}\n", "observable", "mean", "err");
  for (const char* k : {"p", "p_el", "p_dis", "sigma", "sigma_xy", "N1", "theta_minus_deg",
                        "eta", "eta_p", "mu", "J", "energy", "Z", "S2", "theta2_deg",
                        "rotation_rate"}) {
    const auto& e = o[k];
    auto num = [](const nlohmann::json& v) {
      return v.is_number() ? fmt::format("{:.6g}", v.get<double>()) : std::string("n/a");
    };
    fmt::print("{:<18} {:>14} {:>12}{}\n", k, num(e["mean"]), num(e["err"]),
               e["converged"].get<bool>() ? "" : "  (error not converged: run longer)");
  }
  if (s.contains("oscillatory")) {
    const auto& w = s["oscillatory"];
    for (const char* k : {"G_prime", "G_double_prime", "I3_over_I1"}) {
      const auto& e = w[k];
      fmt::print("{:<18} {:>14} {:>12}\n", k,
                 e["mean"].is_number() ? fmt::format("{:.6g}", e["mean"].get<double>()) : "n/a",
                 e["err"].is_number() ? fmt::format("{:.6g}", e["err"].get<double>()) : "n/a");
    }
    fmt::print("cycles {} (discarded {}), {} samples, {:.0f} steps/s\n",
               s["cycles"]["total"].get<double>(), s["cycles"]["discard"].get<long>(),
               s["cycles"]["samples"].get<long>(),
               s["performance"]["steps_per_second"].get<double>());
    return;
  }
  fmt::print("strain {} (discarded {}), {} samples, {:.0f} steps/s\n",
             s["strain"]["total"].get<double>(), s["strain"]["discard"].get<double>(),
             s["strain"]["samples"].get<long>(),
             s["performance"]["steps_per_second"].get<double>());
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"shearjam: overdamped shear flow and jamming of 2D spherocylinders"};
  app.set_version_flag("--version", std::string("shearjam ") + shearjam::kVersion);
  app.require_subcommand(1);
  auto* run = app.add_subcommand("run", "run one sheared state point");
  std::string config_path;
  std::vector<std::string> sets;
  shearjam::RunOptions opt;
  run->add_option("CONFIG", config_path, "TOML configuration file")->required();
  run->add_option("--set", sets, "override a config key: section.key=value (repeatable)");
  run->add_option("--out", opt.out_dir, "output directory (overrides output.dir)");
  run->add_flag("--force", opt.force, "replace an output directory that holds another run");
  run->add_flag("--resume", opt.resume,
                "continue the run in the output directory from its checkpoint (starts it if "
                "there is none yet)");
  run->add_flag("--quiet", opt.quiet, "no progress output");
  run->add_option("--threads", opt.threads,
                  "threads of the step loop (0 = every core; default 1); the results are the "
                  "same bits for any count")
      ->check(CLI::Range(0, 1024));
  auto* jam = app.add_subcommand("jam", "jam a packing by compression (section [jam]: quasistatic FIRE or a rate)");
  std::string jam_config;
  std::vector<std::string> jam_sets;
  shearjam::JamOptions jopt;
  jam->add_option("CONFIG", jam_config, "TOML configuration file")->required();
  jam->add_option("--set", jam_sets, "override a config key: section.key=value (repeatable)");
  jam->add_option("--out", jopt.out_dir, "output directory (overrides output.dir)");
  jam->add_flag("--force", jopt.force, "replace an output directory that holds another run");
  jam->add_flag("--resume", jopt.resume, "continue the compression from its checkpoint");
  jam->add_flag("--quiet", jopt.quiet, "no progress output");
  auto* render = app.add_subcommand("render", "draw a configuration of a run (PNG, SVG or PDF)");
  shearjam_cli::RenderArgs ra;
  render->add_option("RUN_DIR", ra.run_dir, "run directory")->required();
  render->add_option("--frame", ra.frame, "trajectory frame K (default: the final configuration)");
  render->add_option("--color", ra.color, "orientation (default), size or stress");
  render->add_flag("--forces", ra.forces, "draw the contact network, width proportional to |F|");
  render->add_option("--width", ra.width, "picture width in pixels (default 1400)");
  render->add_option("-o,--output", ra.out, "output file: .png, .svg or .pdf")->required();
  auto* analyze = app.add_subcommand("analyze", "fits and figures from finished runs");
  shearjam::AnalyzeOptions ao;
  analyze->add_option("RUN_DIR_OR_GLOB", ao.inputs, "run directories (searched recursively) or globs")->required();
  analyze->add_option("--out", ao.out, "output directory for runs.csv, points.csv, fits.json, fig_*")->required();
  analyze->add_option("--config", ao.config_path, "analysis.toml (all keys optional)");
  analyze->add_option("--bootstrap", ao.bootstrap, "bootstrap resamples over runs for the phi_J and scaling fits");
  analyze->add_flag("!--no-figures", ao.figures, "write the tables and fits only");
  auto* sweep = app.add_subcommand("sweep", "run every state point of a plan (locally or under mpirun)");
  shearjam_cli::SweepArgs sa;
  sa.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sweep->add_option("PLAN", sa.plan, "plan: a base config plus a [sweep] section")->required();
  sweep->add_option("--out", sa.out, "directory of the state points (default: sweep)");
  sweep->add_option("--jobs", sa.jobs, "local worker processes (default: the number of cores)");
  sweep->add_flag("--dry-run", sa.dry_run, "list the points, their status and estimated cost");
  sweep->add_flag("--quiet", sa.quiet, "no progress display");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    if (render->parsed()) return shearjam_cli::render_command(ra);
    if (sweep->parsed()) return shearjam_cli::sweep_command(sa);
    if (analyze->parsed()) {
      const auto rep = shearjam::analyze(ao);
      for (const auto& w : rep.warnings) say("shearjam analyze: warning: {}\n", w);
      fmt::print("analyze: {} runs, {} state points -> {}/runs.csv, points.csv, fits.json, report.md\n", rep.runs,
                 rep.points, ao.out);
      for (const auto& e : rep.fits["phi_J"]) { // the headline numbers; everything else is in report.md
        const auto head = fmt::format("analyze: phi_J(alpha = {}, N = {}) from {}0, {:9}: ", e["alpha"].get<double>(),
                                      e["N"].get<long long>(), e["quantity"].get<std::string>(),
                                      e["method"].get<std::string>());
        if (e["status"] == "ok")
          fmt::print("{}{:.4f} +- {:.4f}  (chi2/dof {:.2f}, {} packings)\n", head, e["phi_J"].get<double>(),
                     e["phi_J_err"].get<double>(), e["chi2_dof"].get<double>(), e["used"].size());
        else
          fmt::print("{}not determined ({}; {} packings with a significant yield stress)\n", head,
                     e.value("reason", std::string()), e["used"].size());
      }
      if (!rep.figures.empty())
        fmt::print("analyze: {} figures in {}: {}\n", rep.figures.size(), ao.out, fmt::join(rep.figures, " "));
      return 0;
    }
    if (jam->parsed()) {
      const auto cfg = shearjam::load_config(jam_config, jam_sets);
      install_stop_handlers();
      jopt.stop = &g_stop;
      const auto r = shearjam::jam(cfg, jopt);
      const auto& j = r.summary["jamming"];
      if (r.already_finished) fmt::print("shearjam: the compression is already finished; nothing to do\n");
      fmt::print("phi_J {:.10f}  Z_J {}  Z_J_side_once {}  rattlers {:.4f}  S2 {:.4f}  E/N {:.3e}  "
                 "({} steps, {} FIRE iterations)\n",
                 j["phi_J"].get<double>(), j["Z_J"].dump(), j["Z_J_side_once"].dump(),
                 j["rattler_fraction"].get<double>(), j["S2"].get<double>(),
                 j["energy_per_particle"].get<double>(), j["compressions"].get<long long>(),
                 j["iterations"].get<long long>());
      if (!j["converged"].get<bool>()) {
        say("shearjam: warning: {}\n", j["status"].get<std::string>());
        return 1;
      }
      return 0;
    }
    const auto cfg = shearjam::load_config(config_path, sets);
    install_stop_handlers();
    opt.stop = &g_stop;
    const auto result = shearjam::run(cfg, opt);
    if (result.already_finished) {
      if (cfg.shear.oscillatory())
        fmt::print("shearjam: the run in {} is already finished after {} cycles; nothing to do "
                   "(raise shear.cycles to extend it)\n",
                   opt.out_dir.empty() ? cfg.output.dir : opt.out_dir, cfg.shear.cycles);
      else
        fmt::print("shearjam: the run in {} is already finished at strain {}; nothing to do "
                   "(raise shear.strain to extend it)\n",
                   opt.out_dir.empty() ? cfg.output.dir : opt.out_dir,
                   result.summary["strain"]["total"].get<double>());
      return 0;
    }
    print_table(result.summary);
    return 0;
  } catch (const shearjam::Interrupted& e) {
    say("{}shearjam: {}\n", line_break(), e.what());
    return 4;
  } catch (const shearjam::ConfigError& e) {
    say("shearjam: {}\n", e.what());
    return 2;
  } catch (const shearjam::BlowUp& e) {
    say("{}shearjam: numerical blow-up: {}\n", line_break(), e.what());
    return 3;
  } catch (const shearjam::PlacementError& e) {
    say("shearjam: {}\n", e.what());
    return 2;
  } catch (const shearjam::CheckpointError& e) {
    say("shearjam: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    say("{}shearjam: error: {}\n", line_break(), e.what());
    return 1;
  }
}
