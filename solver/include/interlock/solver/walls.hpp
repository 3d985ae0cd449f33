#pragma once
// Rigid walls: infinite planes, or finite rectangles (so boxes with slots can be built), moved
// at a set velocity or by a servo towards a target normal stress. Contacts with spheres use the
// closest point on the wall, so rectangle edges and corners act too.
#include "interlock/solver/vec.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace interlock::solver {

struct Wall {
  std::string name;
  V4 point;                  // a point of the plane; the rectangle's centre
  V4 normal{0, 0, 1, 0};     // unit, towards the spheres it holds (planes act on their front side only)
  V4 u{1, 0, 0, 0}, v{0, 1, 0, 0}; // in-plane axes of a rectangle
  double half_u = std::numeric_limits<double>::infinity();
  double half_v = std::numeric_limits<double>::infinity();
  V4 velocity;               // m/s
  int material = 0;
  bool active = true;        // inactive walls touch nothing (protective walls after removal)
  V4 point0;                 // position at the last candidate build (staleness)
  // Servo: moves along `normal` so that the spheres' normal stress on it approaches `target`.
  bool servo = false;
  double servo_target = 0;   // Pa
  double servo_area = 0;     // m2 (the stress is |F . normal| / area)
  double servo_gain = 0;     // m/s per Pa
  double servo_max_speed = 0; // m/s
  // Dead weight (a surcharge plate, seed 002), used when mass > 0 and the servo is off: the wall
  // moves along `normal` only, pressed towards the spheres by `load` (N, its weight included)
  // and pushed back by them, with no damping of its own (Engine::move_dead_weight). `mass` is
  // the plate's inertia in kg (times the run's density scaling, like the spheres').
  double mass = 0;
  double load = 0;
  // Accumulated each step: force exerted by the spheres on the wall, and the normal stiffness
  // of its contacts (the servo's gain is limited by it, as in PFC). On a cache line of their
  // own: the main thread writes them every step, the other threads read the geometry and the
  // candidate lists around them.
  alignas(64) V4 force;
  double kn_sum = 0;
  // Candidate spheres (within skin of the wall) and their shear history.
  alignas(64) std::vector<std::int32_t> cand;
  std::vector<V4> fs, mr; // shear force and rolling moment histories
  std::vector<std::int32_t> cand_id; // stable ids of cand at the last build

  bool dead_weight() const { return !servo && mass > 0; }
  bool finite() const { return std::isfinite(half_u) || std::isfinite(half_v); }
  // Closest point of the wall to x; `inside` false when x is behind a one-sided plane.
  V4 closest(const V4& x) const;
  // Contact of a sphere (centre x, radius x.w) with the wall: normal from the wall to the
  // sphere and overlap; false when they do not touch.
  bool touch(const V4& x, V4& n, double& overlap) const;
  // The same for an infinite plane (not finite()), inline for the wall loop. A plane is a thin
  // sheet acting on its front side: a centre behind it is not touched (so planes can stand
  // inside a specimen, as the protective walls around a grid do).
  bool touch_plane(const V4& x, V4& n, double& overlap) const {
    const double dn = dot(x - point, normal);
    if (dn >= x.w || dn <= 0)
      return false;
    n = normal;
    overlap = x.w - dn;
    return true;
  }
};

// Makes `w` a dead weight pressed towards the spheres by `load` (N), of `mass` kg (0: the load's
// own, load / 9.80665 m/s2) times the run's density scaling; the servo off, at rest.
void make_dead_weight(Wall& w, double load, double mass, double density_scaling);

// A membrane (seed 004): rectangles on the faces of a regular prism of `segments` sides around
// the cylinder of `radius` about the vertical axis through `centre` (its base), tangent at the
// radius, in `layers` rows over `height`. Each moves along its inward normal only (radially)
// under its own servo to `pressure` (servo on when `servo_on`). Named NAME.LAYER.SEGMENT.
struct MembraneSpec {
  std::string name;
  V4 centre;
  double radius = 0, height = 0, pressure = 0, gain = 0, max_speed = 0;
  int layers = 1, segments = 12, material = 0;
  bool servo_on = true;
};
void add_membrane(std::vector<Wall>& walls, const MembraneSpec& m);

} // namespace interlock::solver
