#pragma once
// From a scene to a ready engine: materials, the contact table, walls, grids, clumps, spheres,
// and the stages the run goes through (one for a plain scene; a protocol's for a test).
#include "interlock/core/specimen.hpp"
#include "interlock/solver/bodies/grid.hpp"
#include "interlock/solver/engine.hpp"
#include "interlock/solver/scene.hpp"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace interlock::solver {

struct GridRecord {
  std::string name, file;
  int first_id = -1; // -1: not in the engine yet (a protocol inserts it in a stage)
  V4 offset;         // where it was placed
  Specimen spec;
  std::string material;
  double bond_tau_v = 0, bond_prestrain = 0; // set by [effects] (effects.hpp)
};

// Figures a run measures (achieved density, peak force, ...), and a protocol's own state between
// stages: written to run.h5 /report and carried through checkpoints.
using Report = std::vector<std::pair<std::string, double>>;
double report_get(const Report& r, const std::string& key, double fallback = NAN);
void report_set(Report& r, const std::string& key, double value);

struct Setup;

// A stage: entry actions once, a control before every step, ends at `max_duration` of
// simulated time or earlier when `done` holds (checked every 50 steps after `min_duration`).
// Everything a stage changes lives in the engine or the report, so a resumed run needs no replay.
struct Stage {
  std::string name;
  double max_duration = 0, min_duration = 0;
  std::function<void(Setup&)> enter, leave;
  std::function<void(Setup&, double t)> control; // t: time since the stage began
  std::function<bool(const Setup&)> done;
  // Past max_duration the stage goes on, up to extend_to, while extend holds (a compaction
  // plate still on its way to its level).
  double extend_to = 0;
  std::function<bool(const Setup&)> extend;
  // Frames every this much simulated time within the stage, counted from its start (0: the
  // run's frame_interval); the stage ends with a frame either way.
  double frame_interval = 0;
};

struct Setup {
  Engine engine;
  std::vector<std::string> materials;
  std::vector<double> density; // per material, kg/m3
  std::vector<double> mass_scaling; // per material, on top of density_scaling
  std::vector<GridRecord> grids;
  std::vector<Stage> stages;
  Report report;
  // Extra time-series columns a protocol logs, and their values now.
  std::vector<std::string> extra_series;
  std::function<void(const Setup&, std::vector<double>&)> extra_row;
  double duration = 0, frame_dt = 0, series_dt = 0, checkpoint_dt = 0;
  double density_scaling = 1;
  double dt_fixed = 0, dt_safety = 0.5;
  std::string protocol; // "" for a plain scene

  int material_id(const std::string& name, const std::string& where) const;
  // Rebuilds the neighbour lists and sets the time step (the scene's dt, or the critical
  // estimate for the bodies present now); recorded in the report under `stage.dt [s]`.
  void retime(const std::string& stage);
  // Adds grid `g` to the engine at `offset` (its clamp held fixed, density scaling applied).
  void insert_grid(size_t g, const V4& offset);
  // Changes the mass scaling of one material's free spheres (a grid) mid-run: inertia rescaled,
  // weight kept real; then call retime.
  void set_mass_scaling(int material, double factor);
  // set_mass_scaling, retime, and the material's inertia against the rest in the report under
  // `stage.inertia_ratio [-]` (inertia_ratio below).
  void rescale_material(int material, double factor, const std::string& stage);
  // The inertial (scaled) mass of one material's free spheres over that of every other moving
  // body (clumps and free spheres): how much a scaled grid's inertia outweighs the aggregate's.
  double inertia_ratio(int material) const;
  // Applies the scene's density scaling to the spheres and clumps added from `first_sphere`
  // and `first_clump` on.
  void scale_inertia(size_t first_sphere, size_t first_clump);
};

// Throws Error naming the scene, section, key and value on anything inconsistent (a missing
// contact pair, an unknown material, a missing file, a zero normal, an overfull box).
Setup build_setup(const Scene& sc);

} // namespace interlock::solver
