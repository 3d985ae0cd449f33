#pragma once
// Spatial queries on a closed mesh (CGAL AABB tree, kept inside mesh_query.cpp): closest
// points, inside tests, and the exact inside intervals of the mesh along lines parallel to x.
#include "interlock/clumpgen/mesh.hpp"

#include <memory>
#include <utility>
#include <vector>

namespace interlock::clumpgen {

class MeshQuery {
public:
  explicit MeshQuery(const Mesh& m);
  ~MeshQuery();
  MeshQuery(const MeshQuery&) = delete;
  MeshQuery& operator=(const MeshQuery&) = delete;

  Vec3 closest(const Vec3& p) const;
  double distance(const Vec3& p) const;
  bool inside(const Vec3& p) const;
  // Sorted x-intervals where the line {(x, y, z)} is inside the mesh.
  std::vector<std::pair<double, double>> inside_along_x(double y, double z) const;
  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Vec3 lo_{}, hi_{};
};

} // namespace interlock::clumpgen
