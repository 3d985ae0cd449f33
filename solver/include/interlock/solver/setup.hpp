#pragma once
// From a scene to a ready engine: materials, the contact table, walls, grids, clumps, spheres.
#include "interlock/core/specimen.hpp"
#include "interlock/solver/bodies/grid.hpp"
#include "interlock/solver/engine.hpp"
#include "interlock/solver/scene.hpp"

#include <string>
#include <vector>

namespace interlock::solver {

struct GridRecord {
  std::string name, file;
  int first_id = 0;
  Specimen spec;
};

struct Setup {
  Engine engine;
  std::vector<std::string> materials;
  std::vector<GridRecord> grids;
  double duration = 0, frame_dt = 0, series_dt = 0, checkpoint_dt = 0;
  double density_scaling = 1;
};

// Throws Error naming the scene, section, key and value on anything inconsistent (a missing
// contact pair, an unknown material, a missing file, a zero normal, an overfull box).
Setup build_setup(const Scene& sc);

} // namespace interlock::solver
