#pragma once
// Linear and nonlinear viscoelastic response from an oscillatory run: with the strain
// gamma(t) = gamma_0 sin(omega t), the shear stress over one period is expanded as
//   sigma_xy(t) = sum_n [a_n sin(n omega t) + b_n cos(n omega t)],
// and G' = a_1 / gamma_0 (in phase with the strain: elastic), G'' = b_1 / gamma_0 (in phase
// with the rate: viscous); I_n / I_1 = |c_n| / |c_1| measures the higher harmonics (LAOS).
// Samples are evenly spaced over whole periods (Schedule), so the sums are exact discrete
// Fourier coefficients for n < samples_per_cycle / 2.
#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "shearjam/config.hpp"
#include "shearjam/observables.hpp"
#include "shearjam/schedule.hpp"

namespace shearjam {

// Fourier coefficients of one period of M evenly spaced values y_m at phases 2 pi (m+1)/M
// (m = 0..M-1; the sample at the period's end, as the schedule takes them).
struct Harmonic {
  double a = 0.0, b = 0.0; // coefficients of sin(n phase) and cos(n phase)
};
Harmonic harmonic(const double* y, std::size_t M, int n);

// Per-period moduli and harmonic ratios over the averaged periods, then their means with
// blocked errors (each period one value). Throws nothing; with no averaged period the block
// holds nulls.
nlohmann::json oscillatory_block(const Config& c, const Schedule& sch,
                                 const std::vector<Sample>& samples);

// Turns a make_summary() result into the oscillatory one: "cycles" instead of "strain",
// observables averaged over the steady periods (eta, J per unit amplitude * omega), and the
// "oscillatory" block.
void add_oscillatory_summary(const Config& c, const Schedule& sch,
                             const std::vector<Sample>& samples, nlohmann::json& summary);

} // namespace shearjam
