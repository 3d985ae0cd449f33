#pragma once
// ParaView output: spheres as points (radius and tags as point data, glyph them with Sphere
// scaled by "radius") and bonds or contacts as lines with cell data. VTK stays inside the .cpp.
#include "interlock/core/specimen.hpp"

#include <string>
#include <vector>

namespace interlock {

struct PointField {
  std::string name;
  std::vector<double> values; // size = points × components
  int components = 1;
};

struct PolyData {
  std::vector<Vec3> points;
  std::vector<PointField> point_fields;
  std::vector<std::array<std::int32_t, 2>> lines;
  std::vector<PointField> line_fields; // one value (x components) per line
  std::vector<std::array<std::int32_t, 3>> triangles;
};

// Writes a .vtp (XML PolyData, binary appended) atomically.
void write_vtp(const std::string& path, const PolyData& data);

// The specimen as PolyData: radius, element, kind, family, u, lateral, edge, layer, clamp on the
// points; bond class and d0 on the lines.
PolyData specimen_polydata(const Specimen& s);

} // namespace interlock
