#pragma once
// `shearjam sweep PLAN.toml [--out DIR] [--jobs K] [--dry-run]` (see sweep_command.cpp).
#include <string>

namespace shearjam_cli {

struct SweepArgs {
  std::string plan, out;
  int jobs = 1;
  bool dry_run = false, quiet = false;
};

// Exit status: 0 every point done, 4 stopped by a signal (points checkpointed; run the same
// command again to continue), 1 some point failed (the others ran), 2 bad plan.
int sweep_command(const SweepArgs& a);

} // namespace shearjam_cli
