#pragma once
// One DEM time step, in order: (re-sort and) rebuild neighbours when stale, clear forces,
// sphere-sphere contacts, walls, integration, wall motion. The parts are free functions on the
// state; the engine only holds the state and calls them in this order.
#include "interlock/solver/interactions.hpp"

namespace interlock::solver {

struct Engine {
  Particles p;
  NeighborList nl;
  std::vector<Wall> walls;
  ContactTable table;
  V4 gravity{0, 0, -9.81, 0};
  double dt = 1e-6;
  double alpha = 0;   // local damping
  double time = 0;
  long steps = 0;
  int threads = 1;
  bool sort = true;   // re-sort spheres by position at each rebuild

  void step();
  void rebuild();
  size_t sphere_contacts() const; // pairs in contact at the last force evaluation
  double kinetic_energy() const;
};

} // namespace interlock::solver
