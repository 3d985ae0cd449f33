// Bond effects on a grid as it is loaded: every bond class of the file.
#include "interlock/solver/effects/hooks.hpp"
#include "interlock/solver/setup.hpp"

#include <algorithm>

namespace interlock::solver::effect_hooks {

// The drawn ribs soften: bonds along MD, CMD and the diagonals; junction, cross-rib and vertical
// bonds keep the file's table.
void softening(GridRecord& g, const std::vector<double>& v) {
  for (BondClass c : {BondClass::AlongMD, BondClass::AlongCMD, BondClass::AlongDiag}) {
    auto& bp = g.spec.bond_params[static_cast<int>(c)];
    bp.soft_eps1 = v[1];
    bp.soft_eps2 = 1e9; // one drop: lambda2 = lambda3
    bp.soft_l1 = 1;
    bp.soft_l2 = bp.soft_l3 = v[0];
  }
}

void breakage(GridRecord& g, const std::vector<double>& v) {
  for (auto& bp : g.spec.bond_params)
    bp.sigma_c = std::min(bp.sigma_c, v[0] * bp.emod);
}

void viscosity(GridRecord& g, const std::vector<double>& v) { g.bond_tau_v = v[0]; }

void prestrain(GridRecord& g, const std::vector<double>& v) { g.bond_prestrain = v[0]; }

} // namespace interlock::solver::effect_hooks
