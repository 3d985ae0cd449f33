#pragma once
// Placing bodies without overlap: rejection sampling of bounding spheres in a box with a cell
// hash, random orientations, and clump templates scaled to a size.
#include "interlock/core/clumps.hpp"
#include "interlock/solver/quaternion.hpp"
#include "interlock/solver/vec.hpp"

#include <array>
#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>

namespace interlock::solver {

class Placer {
public:
  Placer(const V4& lo, const V4& hi, double rmax, std::uint64_t seed);
  // A centre for a bounding sphere of radius r inside the box, clear of every sphere placed so
  // far; false after `tries` rejections.
  bool place(double r, V4& out, int tries = 2000);
  // A centre and orientation for a group of spheres (body-frame centres, w: radius; `bound`
  // their bounding radius about the origin) such that no member overlaps a placed sphere.
  bool place_group(const std::vector<V4>& members, double bound, V4& centre, std::array<double, 4>& q,
                   int tries = 2000);
  void raise_top(double dz) { hi_.z += dz; } // grow the box upwards
  // Restricts centres to the vertical cylinder of radius R about the box's axis (0: the box).
  void set_cylinder(double R) { cyl_r_ = R; }
  const V4& lo() const { return lo_; }
  const V4& hi() const { return hi_; }
  std::mt19937_64& rng() { return rng_; }

private:
  long key(const V4& c) const;
  long cx(double v, double l) const;
  bool free(const V4& c) const;
  void insert(const V4& c) { cells_[key(c)].push_back(c); }
  V4 lo_, hi_;
  double cell_;
  std::mt19937_64 rng_;
  std::unordered_map<long, std::vector<V4>> cells_;
  double cyl_r_ = 0;
  bool in_region(const V4& c, double bound) const;
};

std::array<double, 4> random_quaternion(std::mt19937_64& rng); // uniform on the rotations
double bounding_radius(const ClumpTemplate& t);                 // about the centroid
double equivalent_diameter(const ClumpTemplate& t);             // (6 V_S / pi)^(1/3)
ClumpTemplate scaled(const ClumpTemplate& t, double s);         // lengths x s (V x s^3, I x s^5)

} // namespace interlock::solver
