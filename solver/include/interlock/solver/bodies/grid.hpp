#pragma once
// Bonded-sphere specimens from grid.h5 into the engine: spheres (tagged grid; clamp spheres
// velocity-controlled), parallel bonds with their class parameters.
#include "interlock/core/specimen.hpp"
#include "interlock/solver/engine.hpp"

namespace interlock::solver {

struct GridPlacement {
  V4 offset;             // added to every sphere position, m
  int material = 0;      // contact material of the grid spheres
  bool fix_clamp = true; // clamp spheres move only with the clamp's set velocity
  double bond_tau_v = 0, bond_prestrain = 0; // effects on every bond (contact::BondLaw)
};

// Returns the stable id of the first sphere added (ids are consecutive).
int add_grid(Engine& e, const Specimen& s, const GridPlacement& g);

} // namespace interlock::solver
