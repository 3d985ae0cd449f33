#pragma once
// Laboratory tests as protocols: a scene's [protocol] section names one (`test = "pullout"`)
// and sets its keys; the protocol builds the specimen and the loading in stages (fill, deposit,
// compact, place the grid, load) and logs the quantities the test reports. One registry row
// and one source file per protocol; the keys are declared once (docs/scene.md).
#include "interlock/core/params.hpp"
#include "interlock/solver/setup.hpp"

#include <string>
#include <vector>

namespace interlock::solver {

struct Protocol {
  const char* name;
  void (*declare)(ParamSet&);
  const char* doc;
  void (*build)(Setup&, const Scene&); // walls, stages, series; bodies come in its stages
  // Keys that act only from the stage `test_from` on (the loading after the specimen's
  // preparation): a run started from a state saved before that stage (`[run] start_from`) may
  // differ from the preparing run in these, and in the contact laws and contact effects, but in
  // no other key.
  const char* test_keys = "";
  const char* test_from = "";
  // And the keys that act only from the later stage `motion_from` on (the pull's or the shear's
  // rate and distance): they may differ from a state saved before that stage (also after the
  // normal load).
  const char* motion_keys = "";
  const char* motion_from = "";
  // Keys that act only from `motion_from` on with these settings (a pullout's grid mass in the
  // pull when the grid is released at the pull), or nullptr.
  const char* (*settings_motion_keys)(const ParamSet&) = nullptr;
};

const std::vector<Protocol>& protocols();

// A loading speed rising linearly from zero over `t_ramp` (0: at once), then constant.
inline double ramp_speed(double v, double t_ramp, double t) { return t_ramp > 0 && t < t_ramp ? v * (t / t_ramp) : v; }
// Throws Error naming `where` and the known protocols when `name` is not one.
const Protocol& find_protocol(const std::string& name, const std::string& where);

// The protocols (one source file each, src/protocols/).
void declare_rib_tension(ParamSet&);
void build_rib_tension(Setup&, const Scene&);
void declare_pullout(ParamSet&);
void build_pullout(Setup&, const Scene&);
void declare_direct_shear(ParamSet&);
void build_direct_shear(Setup&, const Scene&);
void declare_aperture_extension(ParamSet&);
void build_aperture_extension(Setup&, const Scene&);
void declare_triaxial(ParamSet&);
void build_triaxial(Setup&, const Scene&);

} // namespace interlock::solver
