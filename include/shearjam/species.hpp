#pragma once
// The per-particle constants of a two-species system as two-entry tables, keyed by
// Particles::type. A step's per-particle passes then read one byte per particle instead of
// up to five doubles (R, a, 1/A, I, e), memory traffic that large systems pay on every
// pass: 5-6% of a step at N = 262,144 (docs/performance.md, session 22). The values are the
// arrays' own, bit for bit, so every result is the same with the tables or without.
#include <cstdint>

#include "shearjam/particles.hpp"

namespace shearjam {

struct Species {
  bool on = false; // every particle's constants are its type's below
  // by type (0 small, 1 big): end-cap radius, spine half-length, 1/A_i and I_i (Eq. 72),
  // e_i = dI_i / I_i (drag_general.hpp)
  double R[2] = {0.0, 0.0}, a[2] = {0.0, 0.0}, inv_area[2] = {0.0, 0.0}, I[2] = {0.0, 0.0},
         e[2] = {0.0, 0.0};
  bool operator==(const Species&) const = default;
};

// The tables of p: on when every type is 0 or 1 and every particle's R, a, I, 1/area and
// dI/I (computed as Mobility does) equal its type's bit for bit; off otherwise (any other
// polydispersity, or no particles), and the kernels then read the arrays.
Species species_of(const Particles& p);

} // namespace shearjam
