#pragma once
// The hooks of the effect rows (effects.hpp): bond effects on a grid's bond classes
// (effects/bond.cpp), contact effects on the contact table (effects/contacts.cpp).
#include "interlock/solver/effects.hpp"

namespace interlock::solver::effect_hooks {

void softening(GridRecord& g, const std::vector<double>& v);
void breakage(GridRecord& g, const std::vector<double>& v);
void viscosity(GridRecord& g, const std::vector<double>& v);
void prestrain(GridRecord& g, const std::vector<double>& v);
void rolling(Setup& st, const MaterialRoles& roles, const std::vector<double>& v);
void grid_friction(Setup& st, const MaterialRoles& roles, const std::vector<double>& v);
void wall_friction(Setup& st, const MaterialRoles& roles, const std::vector<double>& v);

} // namespace interlock::solver::effect_hooks
