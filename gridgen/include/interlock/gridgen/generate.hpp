#pragma once
// Geogrid generation: layout of junctions and ribs, spheres that follow the rib profile, bonds
// found with a cell grid and classed, and the checks. generate() runs them in order.
#include "interlock/gridgen/grid_spec.hpp"

namespace interlock::gridgen {

struct Layout {
  std::vector<Junction> junctions;
  std::vector<Rib> ribs;
  std::vector<std::array<int, 2>> node_ij; // (column, row) of each junction
  int apertures = 0;       // closed apertures (squares/rectangles or triangles)
  double plan_area = 0;    // m2 covered by the junction-centre lattice
};

Layout make_layout(const GridSpec& g);

// Half the extent of a junction along a rib leaving it (m): where the rib's free span starts.
double junction_half(const GridSpec& g);
// Rib width at fraction xi (0..1) of its free span between the junction faces.
double rib_width(const GridSpec& g, double xi);

Spheres place_spheres(const GridSpec& g, const Layout& l);

// Bonds between spheres of one element, or of a rib and its own end junctions, with surface gap
// below g.bond_gap; never between two different ribs (so none spans an aperture).
Bonds make_bonds(const GridSpec& g, const Layout& l, const Spheres& s);
BondClass classify_bond(const Layout& l, const Spheres& s, int a, int b);

Specimen generate(const GridSpec& g);

} // namespace interlock::gridgen
