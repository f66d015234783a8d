#include "shearjam/integrator.hpp"

#include <cmath>
#include <fmt/format.h>

#include "shearjam/drag.hpp"

namespace shearjam {

void overdamped_velocities(const Particles& p, const ForceField& f, double rate, double* vx,
                           double* vy, double* w) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double inv_a = 1.0 / p.area[i];
    vx[i] = rate * p.y[i] + f.fx[i] * inv_a;
    vy[i] = f.fy[i] * inv_a;
    // f(theta) of Eq. 15 with cos 2theta = ux^2 - uy^2 from the pair loop's spine directions.
    const double c2 = f.disks ? 0.0 : f.ux[i] * f.ux[i] - f.uy[i] * f.uy[i];
    w[i] = -rate * drag_f_cos2(c2, p.I[i], p.dI[i]) + f.tau[i] * inv_a / p.I[i];
  }
}

Heun::Heun(double dt, double rate, std::size_t n) : dt_(dt), rate_(rate) {
  f_.resize(n);
  for (auto* v : {&x0_, &y0_, &th0_, &vx1_, &vy1_, &w1_, &vx2_, &vy2_, &w2_}) v->assign(n, 0.0);
}

void Heun::check_crossed(std::int64_t n) const {
  if (tot_.crossed == 0) return;
  throw BlowUp(fmt::format("spines of particles {} and {} crossed (overlap too large) at step {}, "
                           "strain {:.6f}",
                           tot_.crossed_i, tot_.crossed_j, n, strain_at(n)),
               n, strain_at(n));
}

void Heun::first_stage(Particles& p, Box& box, NeighborList& nl, std::int64_t n,
                       Sample* sample) {
  const double g = box_strain_at(n);
  box.gamma = lees_edwards_offset(g);
  nl.update(p, box, g);
  compute_forces(p, box, nl, f_, tot_, sample != nullptr, sample ? &rec_ : nullptr);
  check_crossed(n);
  overdamped_velocities(p, f_, rate_, vx1_.data(), vy1_.data(), w1_.data());
  if (sample) {
    measure(p, box, tot_, w1_.data(), rate_, strain_at(n), *sample);
    measure_contacts(p, rec_, bins_, *sample, hist_);
  }
}

void Heun::sample_only(Particles& p, Box& box, NeighborList& nl, std::int64_t n,
                       Sample& sample) {
  first_stage(p, box, nl, n, &sample);
}

void Heun::step(Particles& p, Box& box, NeighborList& nl, std::int64_t n, Sample* sample) {
  const std::size_t np = p.size();
  first_stage(p, box, nl, n, sample);
  // predictor
  for (std::size_t i = 0; i < np; ++i) {
    x0_[i] = p.x[i];
    y0_[i] = p.y[i];
    th0_[i] = p.theta[i];
    p.x[i] += dt_ * vx1_[i];
    p.y[i] += dt_ * vy1_[i];
    p.theta[i] += dt_ * w1_[i];
  }
  const double g1 = box_strain_at(n + 1);
  box.gamma = lees_edwards_offset(g1);
  nl.update(p, box, g1);
  compute_forces(p, box, nl, f_, tot_, false);
  check_crossed(n);
  overdamped_velocities(p, f_, rate_, vx2_.data(), vy2_.data(), w2_.data());
  // corrector, then wrap into the primary cell
  const double h = 0.5 * dt_, L = box.L;
  bool finite = true;
  for (std::size_t i = 0; i < np; ++i) {
    double x = x0_[i] + h * (vx1_[i] + vx2_[i]);
    double y = y0_[i] + h * (vy1_[i] + vy2_[i]);
    p.theta[i] = th0_[i] + h * (w1_[i] + w2_[i]);
    finite = finite && std::isfinite(x) && std::isfinite(y) && std::isfinite(p.theta[i]);
    if (y < 0.0 || y >= L || x < 0.0 || x >= L) {
      const Box::Shift sh = box.wrap(x, y);
      nl.on_wrap(i, sh.ny, sh.nx, box, g1);
    }
    p.x[i] = x;
    p.y[i] = y;
  }
  if (!finite)
    throw BlowUp(fmt::format("non-finite position or angle after step {}, strain {:.6f}", n,
                             strain_at(n + 1)),
                 n, strain_at(n + 1));
}

} // namespace shearjam
