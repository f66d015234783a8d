#include "shearjam/reorder.hpp"

#include <numeric>

#include "shearjam/init.hpp"

namespace shearjam {

void renumber(Particles& p, double row_height) {
  if (p.tag.size() != p.size()) {
    p.tag.resize(p.size());
    std::iota(p.tag.begin(), p.tag.end(), 0);
  }
  order_by_rows(p, row_height);
}

} // namespace shearjam
