#pragma once
// Scenes are TOML. [run] holds the run's settings; every other section is a named instance of
// a kind listed in the registry (material, contact, wall, grid, clumps, spheres), e.g.
// [wall.floor] or [contact.agg-grid]. Each kind declares its keys once (default, unit, range,
// doc): that table validates the file, names the key and value in every error, and writes
// docs/scene.md.
#include "interlock/core/params.hpp"

#include <string>
#include <vector>

namespace interlock::solver {

struct SceneSection {
  std::string kind, name;
  ParamSet params;
};

struct Scene {
  std::string path, text;
  ParamSet run;
  ParamSet effects;         // [effects]: candidate effects, all off by default (effects.hpp)
  std::string protocol;     // [protocol] test = "..." ("" when the scene has none)
  ParamSet protocol_params; // that protocol's keys
  std::vector<SceneSection> sections;
  // KEY=VALUE overrides from the command line: "run.dt=1e-6", "protocol.normal_stress=25 kPa",
  // "contact.agg.mu=0.6". Appended to the scene text (provenance, checkpoint identity).
  void set(const std::string& assignment);
  std::vector<const SceneSection*> of(const std::string& kind) const;
};

struct SectionKind {
  const char* kind;
  void (*declare)(ParamSet&);
  const char* doc;
};
const std::vector<SectionKind>& section_kinds(); // the registry: one row per kind
void declare_run(ParamSet& p);

Scene read_scene(const std::string& path, const std::vector<std::string>& overrides = {});
Scene parse_scene(const std::string& text, const std::string& source);
std::string scene_reference_markdown();

} // namespace interlock::solver
