#pragma once
// Candidate physical effects: each one a row of this registry, with its parameters declared in
// the scene's [effects] section. Every parameter's default is its null value, which leaves the
// model exactly as the scene and its files describe it ("off"); docs/diagnose.md lists them.
// The diagnose workflow (postproc diagnose) switches them on one at a time through
// `--set effects.KEY=VALUE`; a user can set them in a scene like any other key.
#include "interlock/core/params.hpp"

#include <string>
#include <vector>

namespace interlock::solver {

struct Setup;
struct GridRecord;

// Which materials play which part, for effects that act on a class of contacts.
struct MaterialRoles {
  std::vector<char> grid, wall; // per material id; the rest are aggregate
};

struct EffectParam {
  const char* key;      // in [effects]
  double null_value;    // default: the effect is off
  double lo, hi;        // the range a fit may explore (and the key's valid range)
  const char* unit;     // of a bare number ("" for SI or dimensionless)
  Dim dim;
  const char* doc;
};

struct EffectRow {
  const char* name;
  const char* doc;
  std::vector<EffectParam> params; // params[0] switches it: off at its null value
  // Hooks, either may be null: on a grid as it is loaded (its bond classes), and on the contact
  // table once it is built. `v` holds the row's parameter values in order.
  void (*on_grid)(GridRecord&, const std::vector<double>& v);
  void (*on_contacts)(Setup&, const MaterialRoles&, const std::vector<double>& v);
};

const std::vector<EffectRow>& effects();
const EffectRow& find_effect(const std::string& name, const std::string& where);
void declare_effects(ParamSet& p);
// The row's values from the scene's [effects]; `on` is false when the switch is at its null.
std::vector<double> effect_values(const EffectRow& r, const ParamSet& p, bool* on = nullptr);
void apply_grid_effects(const ParamSet& p, GridRecord& g);
void apply_contact_effects(const ParamSet& p, Setup& st, const MaterialRoles& roles);

} // namespace interlock::solver
