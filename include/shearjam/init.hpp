#pragma once
// Random initial configuration (paper Sec. II A): particles placed one by one at uniformly
// random positions and orientations, retrying any placement whose spine would intersect a spine
// already placed. Overlaps of the rounded caps are allowed (a finite-energy start).
#include <cstdint>
#include <stdexcept>

#include "shearjam/box.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

class PlacementError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Places all particles of p in the box (Lees-Edwards offset zero). At most max_tries attempts
// per particle; throws PlacementError when a particle cannot be placed.
void place_random(Particles& p, const Box& box, std::uint64_t seed,
                  std::int64_t max_tries = 1'000'000);

} // namespace shearjam
