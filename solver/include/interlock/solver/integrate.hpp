#pragma once
// Central-difference (leapfrog) integration as in PFC: v(t+dt/2) = v(t-dt/2) + dt F(t)/m,
// x(t+dt) = x(t) + dt v(t+dt/2), with PFC local damping F_d = -alpha |F| sign(v) per degree of
// freedom (PHYSICS.md "Local damping and time step").
#include "interlock/solver/particles.hpp"
#include "interlock/solver/ranges.hpp"

namespace interlock::solver {

// Free spheres only (inverse mass > 0); clump members and fixed spheres are left alone.
// Returns nothing; forces include contacts, bonds and walls, gravity is added here. Each
// thread takes its range (one range when `r` does not cover the spheres).
void integrate_spheres(Particles& p, const V4& gravity, double dt, double alpha, const ThreadRanges& r);
// The spheres [lo, hi) only (for a team run by the caller).
void integrate_range(Particles& p, const V4& gravity, double dt, double alpha, int lo, int hi);

} // namespace interlock::solver
