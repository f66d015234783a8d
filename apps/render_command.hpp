#pragma once
// `shearjam render RUN_DIR [--frame K] [--color orientation|size|stress] [--forces] -o FILE`
#include <string>

namespace shearjam_cli {

struct RenderArgs {
  std::string run_dir, out, color = "orientation";
  long frame = -1; // -1: final.gsd (or the last trajectory frame if there is none)
  bool forces = false;
  int width = 1400;
};

// Renders and returns the exit status (0, or 2 for bad input with a message on stderr).
int render_command(const RenderArgs& a);

} // namespace shearjam_cli
