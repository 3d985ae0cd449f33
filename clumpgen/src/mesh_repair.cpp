// Mesh checks and repair with CGAL's Polygon Mesh Processing. CGAL stays inside this file.
#include "cgal_mesh.hpp"
#include "interlock/clumpgen/mesh.hpp"
#include "interlock/core/error.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <fmt/format.h>
#include <map>
#include <set>

namespace interlock::clumpgen {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SM = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
using Polygon = std::vector<std::size_t>;

struct EdgeCount {
  size_t border = 0, non_manifold = 0;
};

EdgeCount count_edges(const std::vector<Polygon>& polys) {
  std::map<std::pair<size_t, size_t>, int> n;
  for (const auto& p : polys)
    for (size_t k = 0; k < p.size(); ++k) {
      const size_t a = p[k], b = p[(k + 1) % p.size()];
      ++n[{std::min(a, b), std::max(a, b)}];
    }
  EdgeCount c;
  for (const auto& [e, k] : n) {
    c.border += k == 1;
    c.non_manifold += k > 2;
  }
  return c;
}

} // namespace

std::string MeshReport::text() const {
  return fmt::format("read {} vertices / {} faces; {} vertices / {} faces after cleaning; "
                     "{} duplicate vertices welded, {} degenerate faces removed, {} faces "
                     "reoriented, {} border edges, {} holes filled, {} non-manifold edges",
                     vertices_read, faces_read, vertices, faces, welded, degenerate_removed,
                     reoriented, border_edges, holes_filled, non_manifold);
}

Mesh clean_mesh(const Mesh& in, bool repair, const std::string& source, MeshReport* report) {
  MeshReport r;
  r.vertices_read = in.v.size();
  r.faces_read = in.f.size();
  std::vector<Point> pts;
  pts.reserve(in.v.size());
  for (const auto& p : in.v)
    pts.emplace_back(p[0], p[1], p[2]);
  std::vector<Polygon> polys;
  polys.reserve(in.f.size());
  for (const auto& t : in.f)
    polys.push_back({static_cast<size_t>(t[0]), static_cast<size_t>(t[1]), static_cast<size_t>(t[2])});

  // Welding: merge_duplicate_points reports the count; degenerate faces by difference.
  r.welded = PMP::merge_duplicate_points_in_polygon_soup(pts, polys);
  const size_t before = polys.size();
  PMP::repair_polygon_soup(pts, polys);
  r.degenerate_removed = before - polys.size();
  if (polys.empty())
    fail(source, "empty mesh: every face is degenerate");

  const EdgeCount ec = count_edges(polys);
  r.border_edges = ec.border;
  r.non_manifold = ec.non_manifold;
  if (ec.non_manifold > 0 && !repair)
    fail(source, "non-manifold edges", std::to_string(ec.non_manifold),
         "edges shared by more than two faces; pass --repair to split them");
  if (ec.border > 0 && !repair)
    fail(source, "boundary edges", std::to_string(ec.border),
         "the mesh is not closed (it has a hole); pass --repair to fill it");

  const auto polys_before = polys;
  PMP::orient_polygon_soup(pts, polys);
  for (size_t i = 0; i < polys.size() && i < polys_before.size(); ++i)
    r.reoriented += polys[i] != polys_before[i] &&
                    std::set<size_t>(polys[i].begin(), polys[i].end()) ==
                        std::set<size_t>(polys_before[i].begin(), polys_before[i].end());
  SM sm;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);

  if (!CGAL::is_closed(sm)) {
    std::vector<SM::Halfedge_index> borders;
    PMP::extract_boundary_cycles(sm, std::back_inserter(borders));
    for (auto h : borders) {
      std::vector<SM::Face_index> patch;
      PMP::triangulate_hole(sm, h, std::back_inserter(patch));
      ++r.holes_filled;
    }
    if (!CGAL::is_closed(sm))
      fail(source, "holes could not be filled: the mesh stays open after repair");
  }
  if (!PMP::is_outward_oriented(sm)) {
    PMP::reverse_face_orientations(sm);
    r.reoriented = sm.number_of_faces() - r.reoriented;
  }
  if (PMP::does_self_intersect(sm)) {
    std::vector<std::pair<SM::Face_index, SM::Face_index>> pairs;
    PMP::self_intersections(sm, std::back_inserter(pairs));
    fail(source, "self-intersecting face pairs", std::to_string(pairs.size()),
         "the surface crosses itself; fix the scan (no automatic repair)");
  }

  const Mesh out = mesh_from_surface_mesh(sm);
  r.vertices = out.v.size();
  r.faces = out.f.size();
  if (report)
    *report = r;
  return out;
}

} // namespace interlock::clumpgen
