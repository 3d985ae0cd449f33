#include "interlock/solver/bodies/grid.hpp"

namespace interlock::solver {

int add_grid(Engine& e, const Specimen& s, const GridPlacement& g) {
  const int first = static_cast<int>(e.p.size());
  const double rho = s.material.density;
  for (size_t i = 0; i < s.spheres.size(); ++i) {
    const auto& q = s.spheres.pos[i];
    const double r = s.spheres.radius[i];
    const double m = rho * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
    std::uint8_t f = Particles::kGrid;
    if (s.spheres.tag[i].clamp) {
      f |= Particles::kClamp;
      if (g.fix_clamp)
        f |= Particles::kFixed;
    }
    e.p.add({q[0] + g.offset.x, q[1] + g.offset.y, q[2] + g.offset.z, 0}, r, m, g.material, -1, f);
  }
  auto& bonds = e.edit_bonds();
  for (size_t b = 0; b < s.bonds.size(); ++b) {
    const auto& bp = s.bond_params[static_cast<int>(s.bonds.cls[b])];
    contact::BondLaw law;
    law.emod = bp.emod;
    law.kappa = bp.kappa;
    law.lambda_r = bp.lambda_r;
    law.sigma_c = bp.sigma_c;
    law.tau_c = bp.tau_c;
    law.eps1 = bp.soft_eps1;
    law.eps2 = bp.soft_eps2;
    law.l1 = bp.soft_l1;
    law.l2 = bp.soft_l2;
    law.l3 = bp.soft_l3;
    law.tau_v = g.bond_tau_v;
    law.prestrain = g.bond_prestrain;
    const int a = first + s.bonds.pair[b][0], c = first + s.bonds.pair[b][1];
    auto bond = contact::make_bond(a, c, s.spheres.radius[s.bonds.pair[b][0]],
                                   s.spheres.radius[s.bonds.pair[b][1]], s.bonds.d0[b], law);
    bond.cls = static_cast<std::int8_t>(s.bonds.cls[b]);
    bonds.push_back(bond);
  }
  return first;
}

} // namespace interlock::solver
