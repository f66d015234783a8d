#pragma once
// Fault injection for the crash-safety tests: with SHEARJAM_FAULT=NAME:K in the environment,
// the K-th call of fault_point("NAME") kills the process with SIGKILL (as a scheduler or the
// OOM killer would), at a moment a test could not hit reliably from outside: in the middle of
// a checkpoint write ("checkpoint"), between a trajectory frame's data and its index
// ("trajectory"). Without the variable it is a no-op.
#include <string_view>

namespace shearjam {

void fault_point(std::string_view name);

} // namespace shearjam
