#include "render_command.hpp"
#include "say.hpp"

#include <filesystem>
#include <fmt/format.h>

#include "shearjam/analysis/render.hpp"
#include "shearjam/config.hpp"
#include "shearjam/forces.hpp"
#include "shearjam/gsd.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/simulation.hpp"

namespace fs = std::filesystem;

namespace shearjam_cli {

int render_command(const RenderArgs& a) {
  using namespace shearjam;
  const fs::path dir(a.run_dir);
  const Config c = load_config((dir / "config.toml").string());
  std::string file;
  std::int64_t index = -1;
  if (a.frame >= 0) {
    file = (dir / "trajectory.gsd").string();
    index = a.frame;
    if (!fs::exists(file))
      throw ConfigError(fmt::format("render: --frame {}: {} has no trajectory.gsd (set "
                                    "output.trajectory_every)", a.frame, a.run_dir));
  } else {
    file = (dir / "final.gsd").string();
    if (!fs::exists(file)) file = (dir / "trajectory.gsd").string();
  }
  if (a.width < 16 || a.width > 16384)
    throw ConfigError(fmt::format("render: --width {} (allowed: 16 to 16384 pixels)", a.width));
  GsdFrame f;
  try {
    f = read_gsd_frame(file, index);
  } catch (const GsdError& e) {
    throw ConfigError(fmt::format("render: {}", e.what()));
  }
  Particles p = make_bidisperse(static_cast<std::size_t>(c.system.N), c.system.alpha, c.system.radius_ratio);
  if (f.x.size() != p.size())
    throw ConfigError(fmt::format("render: {} holds {} particles, config.toml says N = {}", file, f.x.size(), p.size()));
  p.x.assign(f.x.begin(), f.x.end());
  p.y.assign(f.y.begin(), f.y.end());
  p.theta.assign(f.theta.begin(), f.theta.end());
  const Box box(f.L, f.Ly, f.gamma);
  RenderOptions opt;
  if (a.color == "orientation") opt.color = RenderOptions::Color::Orientation;
  else if (a.color == "size") opt.color = RenderOptions::Color::Size;
  else if (a.color == "stress") opt.color = RenderOptions::Color::Stress;
  else
    throw ConfigError(fmt::format("render: --color {} (allowed: orientation, size, stress)", a.color));
  opt.forces = a.forces;
  opt.width_px = a.width;
  std::vector<ContactRecord> contacts;
  if (opt.forces || opt.color == RenderOptions::Color::Stress) {
    NeighborList nl(default_skin(c.system.alpha));
    nl.build(p, box, 0.0);
    ForceField ff;
    ff.resize(p.size());
    ForceTotals tot;
    compute_forces(p, box, nl, ff, tot, true, &contacts);
  }
  render_configuration(p, box, contacts, opt, a.out);
  fmt::print("render: {} (frame at strain {:.4f}, {} particles, {} contacts) -> {}\n", file, f.strain,
             p.size(), contacts.size(), a.out);
  return 0;
}

} // namespace shearjam_cli
