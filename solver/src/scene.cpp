#include "interlock/solver/scene.hpp"

#include "interlock/core/error.hpp"
#include "interlock/solver/effects.hpp"
#include "interlock/solver/protocols/protocol.hpp"

#include <fstream>
#include <limits>
#include <sstream>
#include <toml++/toml.h>

namespace interlock::solver {
namespace {

void declare_material(ParamSet& p) {
  p.real("density", "2650", Dim::Density, "kg/m3", 0, kInf, true, "solid density");
  p.real("mass_scaling", "1", Dim::None, "", 0, kInf, true,
         "multiplies the inertia of this material's spheres on top of [run] density_scaling, their "
         "weight kept (light, stiff parts such as a grid in quasi-static runs; not for clumps)");
}

void declare_contact(ParamSet& p) {
  p.text("between", "", "the two material names, \"agg grid\"; the section [contact.default] "
                        "applies to pairs no other section names");
  p.choice("form", "deformability", {"deformability", "direct"},
           "deformability: kn = pi Rmin^2 E*/L, ks = kn/kappa (PFC, seeds 000/001); direct: kn, ks "
           "(seeds 002/003)");
  p.real("emod", "2e3", Dim::Stress, "MPa", 0, kInf, false, "contact effective modulus E* (form = deformability)");
  p.real("kappa", "1", Dim::None, "", 0, kInf, true, "kn/ks (form = deformability)");
  p.real("kn", "1e5", Dim::Stiffness, "N/m", 0, kInf, false, "normal stiffness (form = direct)");
  p.real("ks", "1e5", Dim::Stiffness, "N/m", 0, kInf, false, "shear stiffness (form = direct)");
  p.real("mu", "0.5", Dim::None, "", 0, 10, false, "friction coefficient");
  p.text("normal", "linear", "normal part (contact/registry.hpp)");
  p.text("tangential", "coulomb", "tangential part");
  p.text("rolling", "none", "rolling part: none or elastic_plastic");
  p.real("mu_r", "0", Dim::None, "", 0, 10, false, "rolling resistance coefficient (rolling = elastic_plastic)");
  p.real("gamma_n", "0", Dim::None, "", 0, kInf, false,
         "normal viscous damping per unit effective mass, 1/s (0: none)");
}

void declare_wall(ParamSet& p) {
  p.vec3("point", "0 0 0", Dim::Length, "m", "a point of the plane; the rectangle's centre");
  p.vec3("normal", "0 0 1", Dim::None, "", "unit normal towards the spheres");
  p.vec3("u", "1 0 0", Dim::None, "", "first in-plane axis of a rectangle (normal to `normal`)");
  p.real("half_u", "0", Dim::Length, "m", 0, kInf, false, "rectangle half-extent along u (0: infinite plane)");
  p.real("half_v", "0", Dim::Length, "m", 0, kInf, false, "rectangle half-extent along normal x u (0: infinite)");
  p.vec3("velocity", "0 0 0", Dim::Velocity, "m/s", "velocity (velocity control)");
  p.text("material", "wall", "material name");
  p.real("servo_stress", "0", Dim::Stress, "kPa", 0, kInf, false,
         "target normal stress; > 0 switches the wall to stress control along its normal");
  p.real("servo_area", "0", Dim::Area, "m2", 0, kInf, false, "area for the servo stress (0: the rectangle's)");
  p.real("servo_gain", "1e-6", Dim::None, "", 0, kInf, false, "servo gain, m/s per Pa");
  p.real("servo_max_speed", "0.1", Dim::Velocity, "m/s", 0, kInf, false, "servo speed limit");
  p.real("load", "0", Dim::Force, "N", 0, kInf, false,
         "> 0 makes the wall a dead weight (a surcharge plate): pressed towards the spheres by this force "
         "along its normal, moving along it under that and their push (not with servo_stress)");
  p.real("mass", "0", Dim::Mass, "kg", 0, kInf, false,
         "a dead weight's mass (0: the load's own, load / 9.81 m/s2); density_scaling multiplies it");
}

void declare_membrane(ParamSet& p) {
  p.vec3("centre", "0 0 0", Dim::Length, "m", "centre of the cylinder's base");
  p.real("radius", "152.5", Dim::Length, "mm", 0, kInf, true, "cylinder radius (seed 004: 305 mm specimen)");
  p.real("height", "610", Dim::Length, "mm", 0, kInf, true, "cylinder height");
  p.integer("layers", 8, 1, 1000, "segment layers along the height (seed 004: 8)");
  p.integer("segments", 12, 3, 1000, "segments around the circumference (seed 004: 12)");
  p.real("pressure", "34.5", Dim::Stress, "kPa", 0, kInf, true, "confining stress each segment servos to");
  p.real("gain", "1e-6", Dim::None, "", 0, kInf, true, "servo gain, m/s per Pa");
  p.real("max_speed", "0.05", Dim::Velocity, "m/s", 0, kInf, true, "servo speed limit");
  p.text("material", "membrane", "material of the segments (seed 004: frictionless against ballast)");
}

void declare_grid(ParamSet& p) {
  p.text("file", "", "specimen file from gridgen (grid.h5)");
  p.vec3("offset", "0 0 0", Dim::Length, "m", "added to the grid's coordinates");
  p.text("material", "grid", "contact material of the grid spheres");
  p.vec3("clamp_velocity", "0 0 0", Dim::Velocity, "m/s", "velocity of the clamp spheres");
  p.real("bond_emod_scale", "1", Dim::None, "", 0, kInf, true,
         "multiplies the bond modulus E* of every bond class in the file (calibration)");
}

void declare_clumps(ParamSet& p) {
  p.text("file", "", "clump library from clumpgen (clumps.h5)");
  p.text("material", "agg", "contact material (its density gives the mass)");
  p.integer("count", 0, 0, 10000000, "how many clumps to place");
  p.vec3("region_lo", "0 0 0", Dim::Length, "m", "placement box, low corner");
  p.vec3("region_hi", "0.1 0.1 0.1", Dim::Length, "m", "placement box, high corner");
  p.integer("seed", 1, 0, 2147483647, "placement seed (positions, orientations, templates)");
}

void declare_spheres(ParamSet& p) {
  p.text("file", "", "text file of 'x y z r' lines in m ('#' comments); empty: random placement");
  p.text("material", "agg", "contact material (its density gives the mass)");
  p.integer("count", 0, 0, 100000000, "random placement: how many");
  p.real("radius", "5", Dim::Length, "mm", 0, kInf, false, "random placement: radius");
  p.vec3("region_lo", "0 0 0", Dim::Length, "m", "random placement box, low corner");
  p.vec3("region_hi", "0.1 0.1 0.1", Dim::Length, "m", "random placement box, high corner");
  p.integer("seed", 1, 0, 2147483647, "random placement seed");
}

std::string subtable_text(const toml::table& t) {
  std::ostringstream ss;
  ss << t;
  return ss.str();
}

} // namespace

void declare_run(ParamSet& p) {
  p.real("duration", "0.1", Dim::Time, "s", 0, kInf, true, "simulated time");
  p.real("dt", "0", Dim::Time, "s", 0, kInf, false, "time step (0: critical estimate x dt_safety)");
  p.real("dt_safety", "0.5", Dim::None, "", 0, 1, true, "safety factor on the critical time step");
  p.vec3("gravity", "0 0 -9.81", Dim::Acceleration, "m/s2", "gravity");
  p.real("local_damping", "0", Dim::None, "", 0, 1, false, "PFC local damping alpha (seeds: 0.7)");
  p.real("density_scaling", "1", Dim::None, "", 0, kInf, true,
         "multiplies every mass and moment of inertia (quasi-static runs; the time step grows "
         "with its square root); reported in run.h5");
  p.real("skin", "1", Dim::Length, "mm", 0, kInf, true, "Verlet skin");
  p.integer("threads", 1, 0, 256, "OpenMP threads, 0: the cores other processes leave free, measured again every 2 s "
                                  "(only the time depends on them: the same run, bit for bit, on any count)");
  p.real("frame_interval", "0", Dim::Time, "s", 0, kInf, false, "frames in run.h5 every (0: first and last only)");
  p.real("series_interval", "0", Dim::Time, "s", 0, kInf, false, "time-series rows every (0: every 100 steps)");
  p.real("checkpoint_interval", "0", Dim::Time, "s", 0, kInf, false, "checkpoints every (0: none)");
  p.text("save_state", "", "write the run's complete state to this file after the stage save_state_after, and end "
                           "the run there (a prepared specimen for runs with start_from)");
  p.text("save_state_after", "", "the stage after which save_state is written, e.g. \"walls.removed\"");
  p.text("start_from", "", "begin from a state written by save_state (same preparation; the contact laws, contact "
                           "effects and the protocol's loading keys may differ) and go on with its next stage");
}

const std::vector<SectionKind>& section_kinds() {
  static const std::vector<SectionKind> k = {
      {"material", declare_material, "a solid material: [material.NAME]"},
      {"contact", declare_contact, "linear contact law for a pair of materials: [contact.NAME]"},
      {"wall", declare_wall, "a plane or rectangle, velocity or servo controlled: [wall.NAME]"},
      {"membrane", declare_membrane,
       "a cylinder of rigid segments moving radially only, each servoed to the confining stress "
       "(seed 004's 8 x 12 membrane): [membrane.NAME]"},
      {"grid", declare_grid, "a bonded-sphere specimen from gridgen: [grid.NAME]"},
      {"clumps", declare_clumps, "clumps from a clumpgen library placed in a box: [clumps.NAME]"},
      {"spheres", declare_spheres, "free spheres from a file or placed in a box: [spheres.NAME]"},
  };
  return k;
}

std::vector<const SceneSection*> Scene::of(const std::string& kind) const {
  std::vector<const SceneSection*> out;
  for (const auto& s : sections)
    if (s.kind == kind)
      out.push_back(&s);
  return out;
}

Scene parse_scene(const std::string& text, const std::string& source) {
  Scene sc;
  sc.path = source;
  sc.text = text;
  declare_run(sc.run);
  declare_effects(sc.effects);
  toml::table t;
  try {
    t = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    fail(source, "TOML error at line " + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    const auto* tbl = node.as_table();
    if (!tbl)
      fail(source, key, "", "top-level keys belong in a section such as [run]");
    if (key == "run") {
      sc.run.set_toml_text(subtable_text(*tbl), source + " [run]");
      continue;
    }
    if (key == "effects") {
      sc.effects.set_toml_text(subtable_text(*tbl), source + " [effects]");
      continue;
    }
    if (key == "protocol") {
      const auto test = (*tbl)["test"].value<std::string>();
      if (!test)
        fail(source + " [protocol]", "test", "", "name the test, e.g. test = \"pullout\"");
      sc.protocol = *test;
      sc.protocol_params.text("test", "", "the test (a protocol name)");
      find_protocol(sc.protocol, source).declare(sc.protocol_params);
      sc.protocol_params.set_toml_text(subtable_text(*tbl), source + " [protocol]");
      continue;
    }
    const SectionKind* kind = nullptr;
    for (const auto& row : section_kinds())
      if (key == row.kind)
        kind = &row;
    if (!kind) {
      std::string list = "run, effects, protocol";
      for (const auto& row : section_kinds())
        list += std::string(", ") + row.kind;
      fail(source, "section", key, "unknown section (known: " + list + ")");
    }
    for (const auto& [name, sub] : *tbl) {
      const auto* st = sub.as_table();
      if (!st)
        fail(source, key + "." + std::string(name.str()), "",
             "expected a named section, e.g. [" + key + ".NAME]");
      SceneSection s;
      s.kind = key;
      s.name = std::string(name.str());
      kind->declare(s.params);
      s.params.set_toml_text(subtable_text(*st), source + " [" + key + "." + s.name + "]");
      sc.sections.push_back(std::move(s));
    }
  }
  return sc;
}

void Scene::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  const auto dot = assignment.rfind('.', eq);
  if (eq == std::string::npos || dot == std::string::npos || dot == 0)
    fail("--set", "value", assignment, "expected SECTION.KEY=VALUE, e.g. protocol.normal_stress=25kPa");
  const std::string section = assignment.substr(0, dot), key = assignment.substr(dot + 1, eq - dot - 1),
                    value = assignment.substr(eq + 1);
  ParamSet* target = nullptr;
  if (section == "run")
    target = &run;
  else if (section == "effects")
    target = &effects;
  else if (section == "protocol")
    target = protocol.empty() ? nullptr : &protocol_params;
  else
    for (auto& s : sections)
      if (s.kind + "." + s.name == section)
        target = &s.params;
  if (!target)
    fail("--set", "section", section, "the scene has no such section");
  if (!target->has(key))
    fail("--set [" + section + "]", "key", key, "unknown key");
  target->set(key, value, "--set " + section);
  text += "\n# --set " + assignment + "\n";
}

Scene read_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in)
    fail(path, "cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  Scene sc = parse_scene(ss.str(), path);
  for (const auto& o : overrides)
    sc.set(o);
  return sc;
}

std::string scene_reference_markdown() {
  std::string out = "# Scene keys\n\nA quantity is a number and a unit, `\"65 mm\"`, `\"2.5 mm/s\"`, `\"50 kPa\"`; a "
                    "bare number is in the unit the key's row names. A unit of another dimension (a "
                    "speed written `\"2.5 mm\"`) is refused by name.\n\n" +
                    units_markdown() + "\n## [run]\n\n";
  ParamSet r;
  declare_run(r);
  out += r.markdown();
  for (const auto& k : section_kinds()) {
    ParamSet p;
    k.declare(p);
    out += std::string("\n## [") + k.kind + ".NAME] — " + k.doc + "\n\n" + p.markdown();
  }
  ParamSet fx;
  declare_effects(fx);
  out += "\n## [effects] — candidate physical effects, each off at its default (docs/diagnose.md)\n\n" + fx.markdown();
  out += "\n# Protocols\n\nA scene with a `[protocol]` section runs a laboratory test: `test` names it, and "
         "the keys below set it up. The scene still declares the materials and contact laws "
         "(and the `[grid.NAME]` the test loads); the protocol builds the walls and the specimen "
         "in stages. See docs/protocols.md.\n";
  for (const auto& pr : protocols()) {
    ParamSet p;
    pr.declare(p);
    out += std::string("\n## [protocol] test = \"") + pr.name + "\" — " + pr.doc + "\n\n" + p.markdown();
  }
  return out;
}

} // namespace interlock::solver
