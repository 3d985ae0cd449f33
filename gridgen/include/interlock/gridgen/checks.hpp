#pragma once
// The generator's checks: counts, connectivity, gaps, pitch, open area, mass per area, rib
// cross-sections from the bond discs and the axial stiffness predicted from the bond chains,
// each beside its nominal value. Names carry their SI unit: "stiffness.MD [N/m]".
#include "interlock/gridgen/generate.hpp"

#include <string>
#include <utility>
#include <vector>

namespace interlock::gridgen {

using Checks = std::vector<std::pair<std::string, double>>;

struct Section {
  double area = 0, i_in = 0, i_out = 0;             // from the bond discs (m2, m4)
  double area_nom = 0, i_in_nom = 0, i_out_nom = 0; // nominal rectangle w x t
};

// Section of rib `rib` cut by the plane normal to its axis at distance s from rib.start.
Section rib_section(const GridSpec& g, const Layout& l, const Specimen& sp, int rib, double s);
// Effective axial rigidity EA (N) of a rib between its junction centres, from the bonds in
// series along the axis and in parallel across each cut (uniform strain along the axis).
double rib_axial_rigidity(const Layout& l, const Specimen& sp, int rib);
// The same for the nominal profile: junction squares/discs and the tapered rib rectangle.
double rib_axial_rigidity_nominal(const GridSpec& g, const Layout& l, int rib);
// Fraction of plan area not covered by the sphere discs, over one interior periodic cell.
double open_area_ratio(const GridSpec& g, const Layout& l, const Spheres& s, double pixel);

// All checks, in a fixed order. Throws Error if the grid is not one connected piece, has an
// isolated sphere, or misses its pitch.
Checks run_checks(const GridSpec& g, const Layout& l, const Specimen& sp);

// Human-readable table of the checks (mm, mm2, mm4, kN/m).
std::string format_checks(const Checks& c);

} // namespace interlock::gridgen
