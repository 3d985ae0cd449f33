#pragma once
// A run: the scene's setup stepped to its duration, with run.h5 output (docs/formats.md):
// named time series, frames with every sphere, contact and bond, the grids' tags; optional
// ParaView series; checkpoints and resume; progress on stderr.
#include "interlock/solver/scene.hpp"

#include <string>

namespace interlock::solver {

struct RunOptions {
  std::string output = "run.h5";
  std::string vtk_dir;     // empty: none
  bool resume = false;
  bool quiet = false;
  int threads = 0;         // 0: the scene's; -1 (--threads auto): the cores other processes leave free
  std::string command_line;
  long stop_after_steps = -1; // testing aid: stop (as if killed) after this many steps
};

// Returns 0 when the run completed and run.h5 is in place. Throws Error on bad input.
int run_scene(const Scene& sc, const RunOptions& o);

} // namespace interlock::solver
