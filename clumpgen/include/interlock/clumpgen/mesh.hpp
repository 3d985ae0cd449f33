#pragma once
// Closed triangle meshes of scanned particles: loading (assimp), checks and repair (CGAL), mass
// properties of the homogeneous polyhedron (Kallay 2006 / Mirtich 1996).
#include "interlock/core/specimen.hpp"

#include <array>
#include <string>
#include <vector>

namespace interlock::clumpgen {

struct Mesh {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f; // counter-clockwise seen from outside
};

// Reads STL (ASCII or binary), OBJ or PLY. Throws Error naming the file on a missing file, an
// unknown format or an empty mesh. Vertices are as stored (not welded).
Mesh load_mesh(const std::string& path);

struct MeshReport {
  size_t vertices_read = 0, faces_read = 0;
  size_t vertices = 0, faces = 0;
  size_t welded = 0;            // duplicate vertices merged
  size_t degenerate_removed = 0;
  size_t reoriented = 0;        // faces flipped for consistent outward orientation
  size_t border_edges = 0;      // before repair
  size_t holes_filled = 0;
  size_t non_manifold = 0;      // non-manifold edges or vertices found
  bool self_intersecting = false;
  std::string text() const;     // one line, for logs and the clump file
};

// Welds duplicate vertices, orients faces consistently and outward, and checks closedness,
// manifoldness and self-intersections. Holes and non-manifold edges are an Error naming the
// source unless `repair` (holes are then filled). Self-intersections are always an Error.
Mesh clean_mesh(const Mesh& in, bool repair, const std::string& source, MeshReport* report);

struct MassProperties {
  double volume = 0;
  Vec3 centroid{};
  std::array<std::array<double, 3>, 3> inertia{}; // about the centroid, per unit density (m5)
  Vec3 principal_moments{};                        // ascending
  std::array<Vec3, 3> principal_axes{};            // rows, right-handed
};

// Requires a closed, outward-oriented mesh (volume > 0); throws otherwise.
MassProperties mass_properties(const Mesh& m, const std::string& source);

void transform(Mesh& m, double scale, const Vec3& shift); // x -> scale * x + shift
void write_stl(const std::string& path, const Mesh& m);   // ASCII STL, atomic
void write_stl_binary(const std::string& path, const Mesh& m); // binary STL (float), atomic
std::string file_hash(const std::string& path);           // fnv1a64 hex of the bytes

} // namespace interlock::clumpgen
