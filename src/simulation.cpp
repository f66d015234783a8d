#include "shearjam/simulation.hpp"
#include "shearjam/schedule.hpp"

#include <cmath>
#include <fmt/format.h>

#include "shearjam/block_split.hpp"
#include "shearjam/gsd.hpp"
#include "shearjam/reorder.hpp"
#include "shearjam/init.hpp"

namespace shearjam {

std::int64_t steps_for(double strain, double rate, double dt) {
  return std::max<std::int64_t>(1, std::llround(strain / (rate * dt)));
}

namespace {

// Minimum imaging is exact only for separations below half the shorter side: L/2 for the
// square box, L exp(-strain)/2 at the end of pure shear (the box's y side shrinks).
void check_box(const Config& c, const NeighborList& nl, const Particles& p, double L) {
  const double range = nl.list_range(p);
  if (!(range < 0.5 * L))
    throw ConfigError(fmt::format(
        "config: system.N = {} is too small for alpha = {} at phi = {}: the box side L = {:.3f} "
        "must exceed twice the interaction range {:.3f} (allowed: larger N or smaller alpha)",
        c.system.N, c.system.alpha, c.system.phi, L, range));
  if (!c.shear.pure()) return;
  const double max_strain = std::log(L / (2.0 * range));
  if (!(c.shear.strain < max_strain))
    throw ConfigError(fmt::format(
        "config: shear.strain = {} is out of range for pure shear of this system (allowed: "
        "strain < ln(L / 2 range) = {:.4f}: the box's y side L exp(-strain) must exceed twice "
        "the interaction range {:.3f}; L = {:.3f}; larger N reaches further)",
        c.shear.strain, max_strain, range, L));
}

// Files from other writers carry single-precision boxes and shapes: agreement to 1e-6 relative.
bool close_to(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); }

// Starts from the last frame of a GSD file; everything that defines the system (N, types,
// shapes, box) must agree with the configuration.
void init_from_file(const Config& c, Particles& p, Box& box, Heun& heun) {
  const std::string key = fmt::format("init.from = {}", nlohmann::json(c.init.from).dump());
  GsdFrame f;
  try {
    f = read_gsd_frame(c.init.from);
  } catch (const GsdError& e) {
    throw ConfigError(fmt::format("config: {}: {}", key, e.what()));
  }
  if (f.x.size() != p.size())
    throw ConfigError(fmt::format("config: {} holds {} particles but system.N = {} (allowed: a "
                                  "file with N particles)",
                                  key, f.x.size(), p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t t = f.type[i];
    if (f.type[i] != p.type[i] || t >= f.type_R.size() || !close_to(f.type_R[t], p.R[i]) ||
        !close_to(f.type_a[t], p.a[i]))
      throw ConfigError(fmt::format(
          "config: {}: particle {} has another size or shape than system.alpha = {}, "
          "radius_ratio = {} give (allowed: a file written for the same alpha and radius_ratio)",
          key, i, c.system.alpha, c.system.radius_ratio));
  }
  if (!close_to(f.Ly, f.L))
    throw ConfigError(fmt::format("config: {}: its box is {} x {}, not square (allowed: a square "
                                  "box; pure shear's final frames are not starting points)",
                                  key, f.L, f.Ly));
  if (!close_to(f.L, box.Lx))
    throw ConfigError(fmt::format("config: {}: its box side L = {} does not match system.phi = {} "
                                  "(L = {}; allowed: the file's packing fraction)",
                                  key, f.L, c.system.phi, box.Lx));
  if (!(std::abs(f.gamma) <= 0.5))
    throw ConfigError(fmt::format("config: {}: Lees-Edwards offset {} outside [-1/2, 1/2]", key, f.gamma));
  if (c.shear.pure() && f.gamma != 0.0)
    throw ConfigError(fmt::format("config: {}: Lees-Edwards offset {}; shear.protocol = \"pure\" "
                                  "needs a configuration without one (allowed: offset 0, e.g. a "
                                  "packing from shearjam jam, or a random start)",
                                  key, f.gamma));
  box.gamma = f.gamma;
  heun.set_box_strain_origin(f.gamma);
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x = f.x[i], y = f.y[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(f.theta[i]))
      throw ConfigError(fmt::format("config: {}: particle {} has a non-finite coordinate", key, i));
    box.wrap(x, y);
    p.x[i] = x;
    p.y[i] = y;
    p.theta[i] = f.theta[i];
  }
}

} // namespace

System::System(const Config& c, double skin)
    : config(c),
      particles(make_bidisperse(static_cast<std::size_t>(c.system.N), c.system.alpha,
                                c.system.radius_ratio)),
      nlist(skin > 0 ? skin : default_skin(c.system.alpha), default_margin(c.system.alpha)),
      heun(c.integrator.dt, flow_of(c), particles), sampler(c.system.alpha) {
  box.set_square(box_length_for(particles, c.system.phi));
  box.gamma = 0.0;
  check_box(c, nlist, particles, box.Lx);
  heun.set_box_length_origin(box.Lx); // used by flows that deform the box
  if (c.init.from.empty()) {
    place_random(particles, box, static_cast<std::uint64_t>(c.system.seed), kPlacementGap);
    if (c.system.N >= kRowOrderMin) // numbered as System::reorder numbers (reorder.hpp)
      order_by_blocks(particles, nlist.list_range(particles), kBlockParticles / 2);
  } else
    init_from_file(c, particles, box, heun);
}

System::System(const Config& c, const RunState& s, double skin)
    : config(c), particles(s.particles), nlist(skin > 0 ? skin : default_skin(c.system.alpha), default_margin(c.system.alpha)),
      heun(c.integrator.dt, flow_of(c), particles), sampler(c.system.alpha), step(s.step) {
  if (particles.size() != static_cast<std::size_t>(c.system.N))
    throw CheckpointError("checkpoint: particle count differs from system.N");
  box.Lx = s.Lx;
  box.Ly = s.Ly;
  box.gamma = s.gamma;
  heun.set_box_length_origin(s.L0);
  heun.set_box_strain_origin(s.box_strain_origin);
  nlist.restore(s.nlist);
  reorder_epoch_ = nlist.builds() / kReorderEvery;
}

void System::reorder() {
  reorder_epoch_ = nlist.builds() / kReorderEvery;
  if (static_cast<std::int64_t>(particles.size()) < reorder_min) return;
  renumber(particles, nlist.list_range(particles));
  nlist.invalidate(); // the next step rebuilds for the new numbering
  heun.forget_count();
}

RunState System::state() const {
  RunState s;
  s.config_toml = to_toml(config);
  s.step = step;
  s.box_strain_origin = heun.box_strain_origin();
  s.particles = particles;
  s.Lx = box.Lx;
  s.Ly = box.Ly;
  s.gamma = box.gamma;
  s.L0 = heun.box_length_origin();
  s.nlist = nlist.state();
  return s;
}

std::int64_t System::advance_unsampled(std::int64_t k, const volatile std::sig_atomic_t* stop) {
  // On the way out of a throwing step, the turns are applied all the same: the state is then
  // lost, but what the caller prints or writes of it keeps its angles.
  struct Flush {
    System& s;
    bool armed = true;
    ~Flush() {
      if (!armed) return;
      try {
        s.heun.defer_turns(s.particles, false);
      } catch (...) { // (a non-finite angle while another error is on its way)
      }
    }
  };
  heun.defer_turns(particles, true);
  Flush guard{*this};
  std::int64_t done = 0;
  for (; done < k && !(stop && *stop); ++done) advance(nullptr);
  guard.armed = false;
  heun.defer_turns(particles, false); // (throws BlowUp for a non-finite angle)
  return done;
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
    sample_now(out.back());
  }
}

} // namespace shearjam
