#include "shearjam/box.hpp"

namespace shearjam {

double lees_edwards_offset(double total_strain) {
  // ceil(g - 1/2) is the number of resets that have happened; the result lies in (-1/2, 1/2].
  return total_strain - std::ceil(total_strain - 0.5);
}

} // namespace shearjam
