#pragma once
// The two compression protocols of `shearjam jam` (jam.hpp) on an in-memory packing; files,
// checkpoints and the summary are jam.cpp's.
#include <csignal>
#include <cstdint>
#include <functional>

#include "shearjam/box.hpp"
#include "shearjam/config.hpp"
#include "shearjam/fire.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

// Packing fraction of particles p in a square box of side L (Eq. 2).
double phi_of(const Particles& p, double L);

// Rescales centres and box affinely to packing fraction phi (orientations unchanged) and
// invalidates the neighbour list. The box's Lees-Edwards offset must be 0.
void rescale_to(Particles& p, Box& box, NeighborList& nl, double phi);

// State of the quasistatic protocol between two minimisations: with the particles of that
// moment it determines the rest of the run exactly (every minimisation starts from rest with
// a freshly built neighbour list).
struct QuasistaticState {
  double phi = 0.0, dphi = 0.0;
  int direction = 0;             // +1 growing, -1 shrinking, 0 before the first step
  bool minimized = false;        // the packing at phi has been minimised
  std::int64_t compressions = 0; // packing-fraction steps done
  std::int64_t iterations = 0;   // FIRE iterations, all minimisations
  std::int64_t unconverged = 0;  // minimisations that reached max_iterations
  std::int64_t last_iterations = 0; // of the last minimisation, all its rounds
  bool last_converged = true;    // the last minimisation reached force_tol (or the floor)
  double energy = 0.0;           // minimised energy per particle at phi (k_e)
  double max_force = 0.0;        // residual generalised force of the last minimisation
  // The round (1..kMinimiseRounds) of the minimisation in progress; 0 between minimisations.
  // A state saved from inside a minimisation (MinimisationHooks) has minimized false, round
  // > 0, and iterations, last_iterations, energy, max_force as at the start of that round.
  int round = 0;
  // "rate" only: the compression that precedes the bisection (steps < 0: not done yet)
  std::int64_t rate_steps = -1;
  double rate_phi = 0.0, rate_pressure = 0.0;
  bool rate_reached = false;
};

enum class JamOutcome { Jammed, TooManySteps, StepUnderflow, Unconverged, Stopped };

// A minimisation that stops at jam.max_iterations with its energy per particle at or above
// jam.energy_low may still fall through the window, so its verdict would be a guess: it goes on
// from where it stopped (FIRE restarted from rest), up to this many rounds in all. An energy in
// the window counts as jammed only once the minimisation converged; still unconverged after
// the last round, the run ends as JamOutcome::Unconverged. (Measured: alpha = 2, N = 64 rods
// were declared jammed at phi 0.811 with a residual force of 1e-8, the size of the contact
// forces themselves, after one round of 2e6 iterations.)
inline constexpr int kMinimiseRounds = 5;
const char* to_string(JamOutcome o);

// Checkpoints from inside a minimisation (one can take longer than a working session: an
// alpha = 4, N = 1024 packing near jamming spent hours in one). on_progress(st, p, box, m) is
// called from inside every minimisation, every FireParams::progress_every iterations and when
// the stop flag ends it; (st, p, m) then continue it exactly: pass them back as the state, the
// particles and `resume`.
struct MinimisationHooks {
  std::function<void(const QuasistaticState&, const Particles&, const Box&, const FireProgress&)>
      on_progress;
  const FireProgress* resume = nullptr; // continue st's minimisation (st.round > 0) from here
};

// Runs the quasistatic protocol from `st` (phi_init, dphi set; or a checkpointed state) to its
// end. on_minimized(st, p, box) is called after every minimisation with the new boundary
// state. On Stopped the particles are half-minimised: restore the last boundary state, or the
// last state hooks.on_progress was given.
JamOutcome compress_quasistatic(
    Particles& p, Box& box, NeighborList& nl, const JamConfig& jc, const FireParams& fp,
    QuasistaticState& st,
    const std::function<void(const QuasistaticState&, const Particles&, const Box&)>& on_minimized,
    const MinimisationHooks& hooks = {});

struct RateCompression {
  std::int64_t steps = 0;
  double phi = 0.0;      // packing fraction reached
  double pressure = 0.0; // elastic pressure at the stop
  bool stopped = false;  // by the stop flag (nothing kept: the protocol restarts on resume)
  bool reached = false;  // p exceeded jam.pressure before phi reached 1
};

// The "rate" protocol's compression: overdamped Heun steps (dt) with v = -rate r + F/A and
// omega = tau/(I A), box side L0 exp(-rate n dt) from the step count n, until the elastic
// pressure first exceeds jc.pressure (checked every step) or phi would pass phi_stop.
RateCompression compress_at_rate(Particles& p, Box& box, NeighborList& nl, const JamConfig& jc,
                                 double dt, const volatile std::sig_atomic_t* stop,
                                 double phi_stop = 0.999);

} // namespace shearjam
