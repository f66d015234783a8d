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

// A per-particle constant in a loop over particles: its entry of an array, or (Typed) its
// type's entry of a two-entry table of Species (the same value: one byte read instead of
// eight). The table is copied in, so that the loops keep it in registers and vectorise.
template <bool Typed> struct ByType {
  const std::uint8_t* __restrict type;
  double small, big;
  ByType(const std::uint8_t* t, const double (&table)[2])
      : type(t), small(table[0]), big(table[1]) {}
  __attribute__((always_inline)) double operator()(const double* __restrict array,
                                                   std::size_t i) const {
    if constexpr (Typed)
      return type[i] != 0 ? big : small;
    else
      return array[i];
  }
};

} // namespace shearjam
