#include "shearjam/schedule.hpp"

#include <cmath>
#include <numbers>

#include "shearjam/simulation.hpp"

namespace shearjam {

Flow flow_of(const Config& c) {
  if (c.shear.oscillatory()) return OscillatoryShear{c.shear.amplitude, c.shear.period};
  if (c.shear.pure()) return PureShear{c.shear.rate};
  return SteadyShear{c.shear.rate};
}

Schedule schedule_for(const Config& c) {
  Schedule s;
  const double dt = c.integrator.dt;
  if (!c.shear.oscillatory()) {
    const double rate = c.shear.rate;
    s.total = steps_for(c.shear.strain, rate, dt);
    s.every = steps_for(c.output.sample_every, rate, dt);
    s.traj_every =
        c.output.trajectory_every > 0 ? steps_for(c.output.trajectory_every, rate, dt) : 0;
    s.discard_strain = c.shear.discard;
    s.rate_scale = rate;
    return s;
  }
  s.steps_per_cycle = std::llround(c.shear.period / dt); // a whole number (validate)
  s.total = c.shear.cycles * s.steps_per_cycle;
  s.every = s.steps_per_cycle / c.shear.samples_per_cycle;
  s.discard_steps = c.shear.discard_cycles * s.steps_per_cycle;
  s.rate_scale = c.shear.amplitude * 2.0 * std::numbers::pi / c.shear.period;
  return s;
}

} // namespace shearjam
