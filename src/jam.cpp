#include "shearjam/jam.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <optional>

#include "shearjam/atomic_file.hpp"
#include "shearjam/checkpoint.hpp"
#include "shearjam/compression.hpp"
#include "shearjam/contacts.hpp"
#include "shearjam/dir_lock.hpp"
#include "shearjam/gsd.hpp"
#include "shearjam/init.hpp"
#include "shearjam/run.hpp"
#include "shearjam/simulation.hpp"
#include "shearjam/trig.hpp"
#include "shearjam/version.hpp"

namespace fs = std::filesystem;

namespace shearjam {

nlohmann::json packing_statistics(const Particles& p, const Box& box, NeighborList& nl,
                                  const AngleBins& bins) {
  ForceField f;
  f.resize(p.size());
  ForceTotals tot;
  std::vector<ContactRecord> rec;
  nl.update(p, box, box.gamma);
  compute_forces(p, box, nl, f, tot, true, &rec);
  Sample s;
  std::vector<double> hist;
  measure_contacts(p, rec, bins, s, hist);
  const double n = static_cast<double>(p.size());
  double c2 = 0.0, s2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double si, ci;
    sin_cos(2.0 * p.theta[i], si, ci);
    c2 += ci;
    s2 += si;
  }
  // contact types with side-side at double weight (Fig. 18), all contacts
  const double w[3] = {static_cast<double>(tot.by_type[0]), static_cast<double>(tot.by_type[1]),
                       2.0 * static_cast<double>(tot.by_type[2])};
  const double wsum = w[0] + w[1] + w[2];
  auto frac = [&](int k) { return wsum > 0 ? nlohmann::json(w[k] / wsum) : nlohmann::json(); };
  auto per_nr = [&](double z) {
    return s.nonrattlers > 0 ? nlohmann::json(z / s.nonrattlers) : nlohmann::json();
  };
  return {{"phi", phi_of(p, box.Lx)},
          {"energy_per_particle", tot.energy / n},
          {"pressure", 0.5 * (tot.virial[0] + tot.virial[3]) / box.area()},
          {"contacts", tot.contacts},
          {"Z", 2.0 * wsum / n},
          {"Z_J", per_nr(s.z_nr)},
          {"Z_J_side_once", per_nr(s.z_nr_once)},
          {"rattler_fraction", 1.0 - s.nonrattlers},
          {"frac_tip_tip", frac(0)},
          {"frac_tip_side", frac(1)},
          {"frac_side_side", frac(2)},
          {"S2", std::hypot(c2, s2) / n}};
}

// FIRE's state inside a checkpoint (the "fire" object of jam-state.json; doubles exact)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FireProgress, it, dt, alpha, last_h, n_pos, vx, vy, vw)

namespace {

const char* const kJamFiles[] = {"config.toml",     "jam-state.json", "jam-state-0.gsd",
                                 "jam-state-1.gsd", "final.gsd",      "summary.json"};

bool holds_run(const fs::path& dir) {
  for (const char* f : kJamFiles)
    if (fs::exists(dir / f)) return true;
  return fs::exists(dir / "checkpoint.bin"); // a shear run
}

nlohmann::json state_json(const QuasistaticState& s) {
  return {{"phi", s.phi},
          {"dphi", s.dphi},
          {"direction", s.direction},
          {"minimized", s.minimized},
          {"compressions", s.compressions},
          {"iterations", s.iterations},
          {"unconverged", s.unconverged},
          {"last_iterations", s.last_iterations},
          {"last_converged", s.last_converged},
          {"energy", s.energy},
          {"max_force", s.max_force},
          {"rate_steps", s.rate_steps},
          {"rate_phi", s.rate_phi},
          {"rate_pressure", s.rate_pressure},
          {"rate_reached", s.rate_reached},
          {"round", s.round}};
}

QuasistaticState state_from(const nlohmann::json& j) {
  QuasistaticState s;
  s.phi = j.at("phi");
  s.dphi = j.at("dphi");
  s.direction = j.at("direction");
  s.minimized = j.at("minimized");
  s.compressions = j.at("compressions");
  s.iterations = j.at("iterations");
  s.unconverged = j.at("unconverged");
  s.last_iterations = j.at("last_iterations");
  s.last_converged = j.value("last_converged", true); // absent before 0.2.4
  s.energy = j.at("energy");
  s.max_force = j.at("max_force");
  s.rate_steps = j.at("rate_steps");
  s.rate_phi = j.at("rate_phi");
  s.rate_pressure = j.at("rate_pressure");
  s.rate_reached = j.at("rate_reached");
  s.round = j.value("round", 0); // absent before 0.2.8 (checkpoints between minimisations only)
  return s;
}

// A boundary of the protocol: state and particles, kept in memory so that a stop in the middle
// of a minimisation writes the last complete one; or, with `fire`, a state from inside a
// minimisation (st.round > 0) that continues it exactly.
struct Boundary {
  QuasistaticState st;
  Particles p;
  Box box;
  std::optional<FireProgress> fire;
};

// Checkpoint: the snapshot goes to the slot the json does not name, then the json (written
// last, atomically) switches to it; after a kill at any moment the json names a whole snapshot.
// Doubles survive the JSON round trip exactly (shortest representation that reads back).
class JamCheckpoint {
public:
  JamCheckpoint(fs::path dir, std::string config_toml)
      : dir_(std::move(dir)), config_(std::move(config_toml)) {}
  void save(const Boundary& b, double wall_seconds) {
    slot_ = 1 - slot_;
    write_gsd_snapshot(gsd(slot_), make_frame(b.p, b.box, static_cast<std::uint64_t>(b.st.compressions), 0.0));
    nlohmann::json j = {{"state", state_json(b.st)},
                        {"slot", slot_},
                        {"wall_seconds", wall_seconds},
                        {"config", config_}};
    if (b.fire) j["fire"] = *b.fire; // inside a minimisation: its FIRE state
    write_file_atomic((dir_ / "jam-state.json").string(), j.dump(1) + "\n");
  }
  // Loads the checkpoint into b (b.p must hold the configured particles); returns wall seconds.
  double load(const Config& c, Boundary& b) {
    const fs::path js = dir_ / "jam-state.json";
    GsdFrame fr;
    double wall = 0.0;
    try {
      std::ifstream in(js);
      const auto j = nlohmann::json::parse(in);
      const Config old = parse_config(j.at("config").get<std::string>(), js.string());
      if (const std::string key = first_difference(c, old); !key.empty())
        throw ConfigError(fmt::format("--resume: {} differs from the checkpointed compression's "
                                      "(use another --out for a new run)", key));
      b.st = state_from(j.at("state"));
      if (j.contains("fire")) b.fire = j.at("fire").get<FireProgress>();
      slot_ = j.at("slot");
      wall = j.at("wall_seconds");
      fr = read_gsd_frame(gsd(slot_));
    } catch (const nlohmann::json::exception& e) {
      throw CheckpointError(fmt::format("checkpoint {}: unreadable ({})", js.string(), e.what()));
    } catch (const GsdError& e) {
      throw CheckpointError(fmt::format("checkpoint {}: {}", js.string(), e.what()));
    }
    if (fr.x.size() != b.p.size() ||
        (b.fire && (b.fire->vx.size() != b.p.size() || b.fire->vy.size() != b.p.size() ||
                    b.fire->vw.size() != b.p.size())))
      throw CheckpointError(fmt::format("checkpoint {}: particle count differs from system.N", js.string()));
    if (b.fire && (b.st.minimized || b.st.round < 1))
      throw CheckpointError(
          fmt::format("checkpoint {}: a FIRE state outside a minimisation", js.string()));
    b.box.set_square(fr.L);
    b.p.x.assign(fr.x.begin(), fr.x.end());
    b.p.y.assign(fr.y.begin(), fr.y.end());
    b.p.theta.assign(fr.theta.begin(), fr.theta.end());
    return wall;
  }

private:
  std::string gsd(int k) const { return (dir_ / fmt::format("jam-state-{}.gsd", k)).string(); }
  fs::path dir_;
  std::string config_;
  int slot_ = 1;
};

// Starts a new output directory (nothing is touched before the configuration is known good).
void start_dir(const fs::path& dir, const JamOptions& opt, std::optional<DirLock>& lock,
               const std::string& config_toml) {
  if (holds_run(dir) && !opt.force)
    throw ConfigError(fmt::format("--out {}: directory already holds a run (use --resume to "
                                  "continue it or --force to replace it)",
                                  dir.string()));
  fs::create_directories(dir);
  if (!lock) lock.emplace(dir, "jam");
  for (const char* f : kJamFiles) fs::remove(dir / f);
  write_file_atomic((dir / "config.toml").string(), config_toml);
}

void random_start(const Config& c, Boundary& b) {
  b.st.phi = c.jam.phi_init;
  b.st.dphi = c.jam.dphi;
  b.box.set_square(box_length_for(b.p, c.jam.phi_init));
  const NeighborList probe(default_skin(c.system.alpha));
  if (!(probe.list_range(b.p) < 0.5 * b.box.Lx))
    throw ConfigError(fmt::format("config: system.N = {} is too small for alpha = {} at "
                                  "jam.phi_init = {}: the box side must exceed twice the "
                                  "interaction range (allowed: larger N)",
                                  c.system.N, c.system.alpha, c.jam.phi_init));
  place_random(b.p, b.box, static_cast<std::uint64_t>(c.system.seed), kPlacementGap);
}

void progress_line(bool quiet, const QuasistaticState& s) {
  if (quiet) return;
  std::fprintf(stderr, "jam: step %lld  phi %.10f  E/N %.3e  dphi %.2e  FIRE %lld its\n",
               static_cast<long long>(s.compressions), s.phi, s.energy, s.dphi,
               static_cast<long long>(s.last_iterations));
}

} // namespace

JamResult jam(const Config& c, const JamOptions& opt) {
  const fs::path dir = opt.out_dir.empty() ? fs::path(c.output.dir) : fs::path(opt.out_dir);
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw ConfigError(fmt::format("--out {}: exists and is not a directory", dir.string()));
  if (!c.init.from.empty())
    throw ConfigError("config: init.from is set, but shearjam jam starts from a random "
                      "placement at jam.phi_init (allowed: init.from = \"\")");
  std::optional<DirLock> lock;
  if (fs::is_directory(dir)) lock.emplace(dir, "jam");
  const std::string config_toml = to_toml(c);
  const bool resuming = opt.resume && fs::exists(dir / "jam-state.json");
  if (resuming && fs::exists(dir / "summary.json")) {
    JamResult r;
    std::ifstream in(dir / "summary.json");
    r.summary = nlohmann::json::parse(in);
    r.already_finished = true;
    return r;
  }
  Boundary cur{
      {},
      make_bidisperse(static_cast<std::size_t>(c.system.N), c.system.alpha, c.system.radius_ratio),
      {},
      {}};
  JamCheckpoint ckpt(dir, config_toml);
  double wall_before = 0.0;
  if (resuming) {
    wall_before = ckpt.load(c, cur);
  } else {
    random_start(c, cur); // may throw PlacementError: nothing written yet
    start_dir(dir, opt, lock, config_toml);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] {
    return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto last_ckpt = std::chrono::steady_clock::now();
  Boundary last = cur; // the last complete boundary
  if (!resuming) ckpt.save(last, wall());
  NeighborList nl(default_skin(c.system.alpha));
  FireParams fp;
  fp.force_tol = c.jam.force_tol;
  fp.max_iterations = c.jam.max_iterations;
  // two decades below the window: decided unjammed (a packing that ends in a jammed minimum in
  // the window would have to climb 100x in energy after passing this low)
  fp.energy_floor = 1e-2 * c.jam.energy_low;
  // Rods minimise the tip-to-spine sum (endpoint_contact.hpp) unless the paper's law is asked
  // for; with the paper's, a parallel side-side contact is tested as a line (line_contacts.hpp),
  // the equilibrium of that energy at its cusp. Disks have no cusp (and the sum would only
  // quadruple each contact): always the paper's.
  const bool endpoints = c.system.alpha > 0.0 && c.jam.contact_law == "endpoints";
  fp.law = endpoints ? MinimiserLaw::Endpoints : MinimiserLaw::Paper;
  if (endpoints) {
    fp.dt_max = kEndpointDtMax;
    fp.force_scale_energy = c.jam.energy_high;
  }
  fp.line_contacts = c.system.alpha > 0.0 && !endpoints;
  fp.stop = opt.stop;

  JamOutcome outcome = JamOutcome::Jammed;
  if (c.jam.protocol == "rate" && cur.st.rate_steps < 0) {
    // The random start's overlaps are minimised away first, so that the pressure measures the
    // contacts the compression makes. This part is not checkpointed: it is deterministic and
    // short, so an interrupted one starts again from the random start on --resume.
    ForceField f0;
    const FireResult r0 = fire_minimize(cur.p, cur.box, nl, 0.0, f0, fp);
    const RateCompression rc =
        r0.stopped ? RateCompression{0, 0.0, 0.0, true, false}
                   : compress_at_rate(cur.p, cur.box, nl, c.jam, c.integrator.dt, opt.stop);
    if (rc.stopped) {
      outcome = JamOutcome::Stopped;
    } else { // the bisection takes over from the packing where p first exceeded jam.pressure
      cur.st.rate_steps = rc.steps;
      cur.st.rate_phi = rc.phi;
      cur.st.rate_pressure = rc.pressure;
      cur.st.rate_reached = rc.reached;
      cur.st.phi = rc.phi;
      cur.st.iterations = r0.iterations;
      last = cur;
      ckpt.save(last, wall());
    }
  }
  auto since_ckpt = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_ckpt).count();
  };
  // Inside a long minimisation: a checkpoint every checkpoint_every seconds, and the state the
  // stop flag ended it at (then written by the Stopped branch below), so that no minimisation
  // has to start again on --resume.
  MinimisationHooks hooks;
  hooks.on_progress = [&](const QuasistaticState& s, const Particles& p, const Box& box,
                          const FireProgress& m) {
    const bool stopping = opt.stop && *opt.stop;
    if (!stopping && since_ckpt() < c.output.checkpoint_every) return;
    last = Boundary{s, p, box, m};
    if (stopping) return;
    ckpt.save(last, wall());
    last_ckpt = std::chrono::steady_clock::now();
  };
  if (cur.fire) hooks.resume = &*cur.fire;
  if (outcome != JamOutcome::Stopped)
    outcome = compress_quasistatic(
        cur.p, cur.box, nl, c.jam, fp, cur.st,
        [&](const QuasistaticState& s, const Particles& p, const Box& box) {
          last.st = s;
          last.p = p;
          last.box = box;
          last.fire.reset();
          progress_line(opt.quiet, s);
          if (since_ckpt() >= c.output.checkpoint_every) {
            ckpt.save(last, wall());
            last_ckpt = std::chrono::steady_clock::now();
          }
        },
        hooks);
  if (outcome == JamOutcome::Stopped) {
    ckpt.save(last, wall());
    throw Interrupted(fmt::format("stopped by a signal at compression step {}, phi {:.10f}; "
                                  "checkpoint written, continue with --resume",
                                  last.st.compressions, last.st.phi),
                      last.st.compressions, 0.0);
  }
  const AngleBins bins(c.system.alpha);
  nlohmann::json jb = packing_statistics(cur.p, cur.box, nl, bins);
  jb["phi_J"] = jb["phi"];
  jb.erase("phi");
  jb["protocol"] = c.jam.protocol;
  // the energy the minimisations used and its minimised value per particle (the window's);
  // energy_per_particle and pressure above are the paper's law at the final configuration
  jb["contact_law"] = endpoints ? "endpoints" : "paper";
  jb["minimised_energy_per_particle"] = cur.st.energy;
  jb["converged"] = outcome == JamOutcome::Jammed;
  jb["status"] = to_string(outcome);
  jb["compressions"] = cur.st.compressions;
  jb["iterations"] = cur.st.iterations;
  jb["final_iterations"] = cur.st.last_iterations;
  jb["unconverged_minimisations"] = cur.st.unconverged;
  jb["residual_force"] = cur.st.max_force;
  if (cur.st.rate_steps >= 0)
    jb["rate_compression"] = {{"steps", cur.st.rate_steps}, {"phi", cur.st.rate_phi},
                              {"pressure", cur.st.rate_pressure}, {"reached", cur.st.rate_reached}};
  JamResult r;
  r.summary["version"] = kVersion;
  r.summary["config"] = to_json(c);
  r.summary["jamming"] = jb;
  r.summary["performance"] = {{"wall_seconds", wall()}, {"threads", 1},
                              {"fire_iterations", cur.st.iterations}};
  write_gsd_snapshot((dir / "final.gsd").string(),
                     make_frame(cur.p, cur.box, static_cast<std::uint64_t>(cur.st.compressions), 0.0));
  write_file_atomic((dir / "summary.json").string(), r.summary.dump(2) + "\n");
  return r;
}

} // namespace shearjam
