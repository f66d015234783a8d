#pragma once
// Compression-driven jamming, `shearjam jam CONFIG.toml [--out DIR]` (section [jam]): the
// comparison the paper draws its conclusion from (Figs. 9, 17, 18; its Ref. 25).
//
// "quasistatic" (O'Hern et al., PRE 68, 011306 (2003)): from a random start at jam.phi_init,
// every step changes phi by +-dphi (an affine rescaling of centres and box) and minimises the
// energy with FIRE (fire.hpp). A minimised energy per particle below jam.energy_low means
// unjammed: grow; above jam.energy_high: overcompressed, shrink; dphi halves at every change of
// direction, until the energy lies in [energy_low, energy_high]: that packing is jammed.
// "rate": the model's overdamped dynamics (Heun, dt = integrator.dt) in a host fluid
// compressing isotropically, v_host = -rate r (G = -rate 1: no vorticity and an isotropic
// strain rate, so no torque from the fluid), box L(t) = L0 exp(-rate t) exactly from the step
// count, until the pressure first exceeds jam.pressure; then FIRE minimises at that phi.
//
// Files in DIR: config.toml; jam-state.json + jam-state-{0,1}.gsd (checkpoint: the json, written
// last, names the exact snapshot to continue from); final.gsd (the jammed packing, a valid
// init.from); summary.json (written last) with the "jamming" block.
#include <nlohmann/json.hpp>

#include "shearjam/angle_histogram.hpp"
#include "shearjam/box.hpp"
#include "shearjam/config.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/particles.hpp"
#include "shearjam/run.hpp"

namespace shearjam {

// The options and result of `shearjam run` serve unchanged (stop is polled between FIRE
// iterations and compression steps).
using JamOptions = RunOptions;
using JamResult = RunResult;

// Contact statistics of a static packing by the paper's rules (Sec. III B): Z_J without
// rattlers (side-side twice) and side-side once, rattler fraction, contact-type fractions
// (side-side with double weight, as Fig. 18), S2, energy per particle and pressure.
nlohmann::json packing_statistics(const Particles& p, const Box& box, NeighborList& nl,
                                  const AngleBins& bins);

// Runs (or continues) the configured compression. Throws ConfigError, CheckpointError,
// BlowUp, Interrupted (after a checkpoint) or std::runtime_error (I/O), as run() does.
JamResult jam(const Config& c, const JamOptions& opt);

} // namespace shearjam
