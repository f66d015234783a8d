#include "shearjam/parallel.hpp"

#include <omp.h>

namespace shearjam {

int resolve_threads(int requested) {
  if (requested >= 1) return requested;
  return std::max(1, omp_get_num_procs()); // honours the affinity mask (taskset, cgroups)
}

} // namespace shearjam
