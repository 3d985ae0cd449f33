#pragma once
// Central-difference (leapfrog) integration as in PFC: v(t+dt/2) = v(t-dt/2) + dt F(t)/m,
// x(t+dt) = x(t) + dt v(t+dt/2), with PFC local damping F_d = -alpha |F| sign(v) per degree of
// freedom (PHYSICS.md "Local damping and time step").
#include "interlock/solver/particles.hpp"
#include "interlock/solver/ranges.hpp"

namespace interlock::solver {

// Free spheres only (inverse mass > 0); clump members and fixed spheres are left alone.
// Forces include contacts, bonds and walls, gravity is added here. Each thread takes its range
// (one range when `r` does not cover the spheres). Returns whether a sphere ended more than
// sqrt(lim2) from its place in `pos0` (the neighbour list's skin check, done while the positions
// are at hand; false without `pos0`).
bool integrate_spheres(Particles& p, const V4& gravity, double dt, double alpha, const ThreadRanges& r,
                       const V4* pos0 = nullptr, double lim2 = 0);
// The spheres [lo, hi) only (for a team run by the caller).
bool integrate_range(Particles& p, const V4& gravity, double dt, double alpha, int lo, int hi,
                     const V4* pos0 = nullptr, double lim2 = 0);
// The same, while asking for this core's own copy of the spheres [clo, chi)'s position,
// velocity and spin lines (`prefetchw`, a few after each chunk of [lo, hi)), which other cores
// have read this step: their integration, next, then does not wait on each store for another
// core to let go of the line. [clo, chi) itself is not moved here.
bool integrate_claiming(Particles& p, const V4& gravity, double dt, double alpha, int lo, int hi, int clo,
                        int chi, const V4* pos0 = nullptr, double lim2 = 0);

} // namespace interlock::solver
