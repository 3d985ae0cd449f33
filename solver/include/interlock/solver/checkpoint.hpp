#pragma once
// Checkpoints: the complete engine state (spheres, neighbour list with histories, walls,
// bonds, clumps, time) in a versioned binary file, written atomically; a resumed run continues
// bit for bit as the uninterrupted one would at the same thread count.
#include "interlock/solver/engine.hpp"

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace interlock::solver {

struct RunProgress {
  long step = 0;           // steps done
  long frames = 0;         // frames written
  std::vector<std::string> series_names;
  std::vector<double> series; // rows x names, flattened
  double next_frame = 0, next_series = 0, next_checkpoint = 0; // simulated times
  int stage = 0;             // current stage
  bool stage_entered = false; // its entry actions are done
  double stage_t0 = 0;       // simulated time at its start
  long in_stage = 0;         // steps past its min_duration: its `done` is asked every 50th
  std::vector<std::pair<std::string, double>> report;
  std::vector<double> frame_times; // figures the stages measured (run.h5 /report)
};

void save_checkpoint(const std::string& path, const Engine& e, const RunProgress& r,
                     const std::string& scene_text);
// Throws Error if the file is not a checkpoint of this scene.
void load_checkpoint(const std::string& path, Engine& e, RunProgress& r, const std::string& scene_text);

// A prepared state: the same content, identified not by the whole scene but by `identity`
// (one "key = value" line per thing a later run must share with the preparing one).
void save_state(const std::string& path, const Engine& e, const RunProgress& r, const std::string& identity);
// The identity text stored in a state (throws when `path` is not a state).
std::string state_identity(const std::string& path);
// Throws Error naming the first line of `identity` the state's differs in.
void load_state(const std::string& path, Engine& e, RunProgress& r, const std::string& identity);

} // namespace interlock::solver
