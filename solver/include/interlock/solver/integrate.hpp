#pragma once
// Central-difference (leapfrog) integration as in PFC: v(t+dt/2) = v(t-dt/2) + dt F(t)/m,
// x(t+dt) = x(t) + dt v(t+dt/2), with PFC local damping F_d = -alpha |F| sign(v) per degree of
// freedom (PHYSICS.md "Local damping and time step").
#include "interlock/solver/particles.hpp"

namespace interlock::solver {

// Free spheres only (inverse mass > 0); clump members and fixed spheres are left alone.
// Returns nothing; forces include contacts, bonds and walls, gravity is added here.
void integrate_spheres(Particles& p, const V4& gravity, double dt, double alpha, int threads = 1);

} // namespace interlock::solver
