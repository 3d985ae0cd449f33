#include "interlock/gridgen/generate.hpp"

#include "interlock/gridgen/checks.hpp"

namespace interlock::gridgen {

Specimen generate(const GridSpec& g) {
  const Layout l = make_layout(g);
  Specimen sp;
  sp.grid_type = g.type == GridType::Biaxial ? "biaxial" : "triaxial";
  sp.spheres = place_spheres(g, l);
  sp.bonds = make_bonds(g, l, sp.spheres);
  sp.bond_params = g.bonds;
  sp.material = g.material;
  sp.junctions = l.junctions;
  sp.ribs = l.ribs;
  sp.checks = run_checks(g, l, sp);
  return sp;
}

} // namespace interlock::gridgen
