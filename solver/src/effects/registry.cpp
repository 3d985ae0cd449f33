// The candidate effects (effects.hpp). One row each: name, doc, declared parameters (the first
// switches it, off at its null value), and the hooks that put it into the model. The bond terms
// themselves live in contact/parallel_bond, the rolling part in contact/rolling.
#include "interlock/solver/effects.hpp"

#include "interlock/core/error.hpp"
#include "interlock/solver/effects/hooks.hpp"

#include <fmt/format.h>

namespace interlock::solver {

const std::vector<EffectRow>& effects() {
  using namespace effect_hooks;
  static const std::vector<EffectRow> rows = {
      {"bond_softening",
       "strain softening of the bond modulus (seed 000 eq 1): beyond a local tensile strain the normal and "
       "bending modulus of the rib bonds (along MD, CMD, diagonal) drop to a fraction lambda (replaces the file's table)",
       {{"softening_lambda", 1, 0.05, 1, "", Dim::None, "modulus fraction beyond the onset (1: off)"},
        {"softening_onset", 0.02, 0.002, 0.2, "", Dim::None, "local bond strain where the modulus drops"}},
       softening, nullptr},
      {"bond_breakage",
       "bond breakage: a bond breaks when its tensile stress (normal plus bending) reaches a strength, here "
       "over the bond modulus E* (a strain-like number; sigma_c = strength x E*)",
       {{"bond_strength", 1e9, 1e-3, 1, "", Dim::None, "tensile strength over E* (1e9: unbreakable, off)"}},
       breakage, nullptr},
      {"bond_viscosity",
       "rate-dependent bond: a Kelvin-Voigt normal term tau_v k_n A v_n beside the elastic bond force",
       {{"bond_viscosity", 0, 0, 0.1, "s", Dim::Time, "relaxation time tau_v (0: off)"}},
       viscosity, nullptr},
      {"bond_prestrain",
       "residual tension of the drawn ribs: every bond starts with the force of a tensile strain eps0",
       {{"bond_prestrain", 0, -0.02, 0.02, "", Dim::None, "initial bond strain (0: off; negative: slack)"}},
       prestrain, nullptr},
      {"rolling_resistance",
       "rolling resistance between aggregate particles (elastic-plastic, Ai et al. 2011)",
       {{"rolling_mu", 0, 0, 0.5, "", Dim::None, "rolling resistance coefficient mu_r (0: off)"}},
       nullptr, rolling},
      {"grid_friction",
       "grid-aggregate friction differing from the scene's: the coefficient of every grid-aggregate pair scaled",
       {{"grid_friction_ratio", 1, 0.2, 3, "", Dim::None, "factor on the grid-aggregate mu (1: off)"}},
       nullptr, grid_friction},
      {"wall_friction",
       "friction on the box walls and plates: every wall-body pair gets this coefficient",
       {{"wall_friction", 0, 0, 1, "", Dim::None, "wall friction coefficient (0: the scene's walls, off)"}},
       nullptr, wall_friction},
  };
  return rows;
}

const EffectRow& find_effect(const std::string& name, const std::string& where) {
  std::string known;
  for (const auto& r : effects()) {
    if (name == r.name)
      return r;
    known += (known.empty() ? "" : ", ") + std::string(r.name);
  }
  fail(where, "effect", name, "unknown effect (known: " + known + ")");
}

void declare_effects(ParamSet& p) {
  for (const auto& r : effects())
    for (const auto& q : r.params)
      p.real(q.key, fmt::format("{}", q.null_value), q.dim, q.unit, q.lo, q.null_value > q.hi ? q.null_value : q.hi,
             false, fmt::format("[{}] {}", r.name, q.doc));
}

std::vector<double> effect_values(const EffectRow& r, const ParamSet& p, bool* on) {
  std::vector<double> v;
  for (const auto& q : r.params)
    v.push_back(p.get_real(q.key));
  if (on)
    *on = v[0] != r.params[0].null_value;
  return v;
}

void apply_grid_effects(const ParamSet& p, GridRecord& g) {
  for (const auto& r : effects()) {
    bool on = false;
    const auto v = effect_values(r, p, &on);
    if (on && r.on_grid)
      r.on_grid(g, v);
  }
}

void apply_contact_effects(const ParamSet& p, Setup& st, const MaterialRoles& roles) {
  for (const auto& r : effects()) {
    bool on = false;
    const auto v = effect_values(r, p, &on);
    if (on && r.on_contacts)
      r.on_contacts(st, roles, v);
  }
}

} // namespace interlock::solver
