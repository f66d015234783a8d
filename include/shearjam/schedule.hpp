#pragma once
// What a configuration asks of the step loop: the flow, how many steps, when to sample and to
// write frames, and which samples are averaged. Steady shear counts in strain (the engine's
// original rules, bit for bit), oscillatory shear in whole periods.
#include <cstdint>

#include "shearjam/config.hpp"
#include "shearjam/flow.hpp"
#include "shearjam/observables.hpp"

namespace shearjam {

// The flow of shear.protocol.
Flow flow_of(const Config& c);

struct Schedule {
  std::int64_t total = 0;           // steps of the run
  std::int64_t every = 1;           // steps between samples: sample k is taken at step (k+1) every
  std::int64_t traj_every = 0;      // steps between trajectory frames, 0 = none
  std::int64_t steps_per_cycle = 0; // oscillatory: steps of one period; 0 for steady shear
  double discard_strain = 0.0;      // steady: samples at strain > this are averaged
  std::int64_t discard_steps = 0;   // oscillatory: samples at step > this are averaged
  double rate_scale = 0.0;          // steady: rate; oscillatory: amplitude omega (1/t0)

  bool oscillatory() const { return steps_per_cycle > 0; }
  // Whether sample k (taken at step (k+1) every, strain `strain`) enters the averages.
  bool averaged(std::size_t k, double strain) const {
    if (!oscillatory()) return strain > discard_strain;
    return static_cast<std::int64_t>(k + 1) * every > discard_steps;
  }
  // Progress in the run's own unit: strain (steady) or periods (oscillatory).
  double progress(std::int64_t step, double strain) const {
    return oscillatory() ? static_cast<double>(step) / static_cast<double>(steps_per_cycle)
                         : strain;
  }
};

Schedule schedule_for(const Config& c);

} // namespace shearjam
