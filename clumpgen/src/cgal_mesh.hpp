#pragma once
// Private to clumpgen's CGAL translation units: Surface_mesh -> Mesh (faces fanned to triangles).
#include "interlock/clumpgen/mesh.hpp"

#include <CGAL/Surface_mesh.h>
#include <map>
#include <vector>

namespace interlock::clumpgen {

template <class Point> Mesh mesh_from_surface_mesh(const CGAL::Surface_mesh<Point>& sm) {
  using SM = CGAL::Surface_mesh<Point>;
  Mesh m;
  std::map<typename SM::Vertex_index, int> id;
  for (auto v : sm.vertices()) {
    id[v] = static_cast<int>(m.v.size());
    const auto& p = sm.point(v);
    m.v.push_back({p.x(), p.y(), p.z()});
  }
  for (auto f : sm.faces()) {
    std::vector<int> ids;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      ids.push_back(id[v]);
    for (size_t k = 1; k + 1 < ids.size(); ++k)
      m.f.push_back({ids[0], ids[k], ids[k + 1]});
  }
  return m;
}

} // namespace interlock::clumpgen
