#pragma once
// Random initial configuration (paper Sec. II A): particles placed one by one at uniformly
// random positions and orientations, retrying any placement whose spine would intersect a spine
// already placed. Overlaps of the rounded caps are allowed (a finite-energy start).
#include <cstdint>
#include <stdexcept>

#include "shearjam/box.hpp"
#include "shearjam/particles.hpp"

namespace shearjam {

// Clearance of the random start: spines are placed at least kPlacementGap (R_i + R_j) apart
// (overlaps of the rounded caps of up to 80% remain). The paper's rule, rejecting only spines
// that intersect, leaves pairs with spine distance ~0: the contact force stays bounded as
// r -> 0, so the first relaxation steps push some of them through each other. Measured at
// alpha = 4, phi = 0.90, rate 1e-4 over the first 2000 steps: with no clearance 3 of 6 seeds
// at N = 1024 and 3 of 4 at N = 4096 crossed; with 0.2, none of 8 (N = 1024), 4 (N = 4096)
// and 3 (N = 16384). The steady state does not depend on the start (paper Sec. II A).
inline constexpr double kPlacementGap = 0.2;

class PlacementError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Places all particles of p in the box (at its Lees-Edwards offset). A placement is retried
// when its spine intersects a spine already placed (the paper's rule) or comes closer to one
// than min_gap * (R_i + R_j), min_gap in [0, 1). At most max_tries attempts per particle;
// throws PlacementError when a particle cannot be placed.
void place_random(Particles& p, const Box& box, std::uint64_t seed, double min_gap,
                  std::int64_t max_tries = 1'000'000);

// Random starts of at least this many particles are numbered by blocks (order_by_blocks,
// reorder.hpp; rows within a block): their arrays no longer fit in a core's cache, and
// neighbours should sit near each other in memory.
inline constexpr std::int64_t kRowOrderMin = 8192;

// Renumbers the particles of each species (runs of equal shape) in the order of rows of height
// row_height in y, and of x within a row, by permuting positions, angles and the tags if there
// are any (Particles::tag, reorder.hpp) only (particles of
// a species are interchangeable). The shear moves particles along x, so this order keeps
// neighbours close in memory for long: a particle leaves its row only by non-affine motion.
void order_by_rows(Particles& p, double row_height);

} // namespace shearjam
