#pragma once
// Clump templates for other engines and for people.
#include "interlock/clumpgen/mesh.hpp"
#include "interlock/core/clumps.hpp"

#include <string>

namespace interlock::clumpgen {

// LAMMPS molecule file (for fix rigid/small): spheres in the principal frame, with the
// polyhedron's mass, centre of mass (origin) and inertia at `density`.
void write_lammps_molecule(const std::string& path, const ClumpTemplate& t, double density);
// Plain "x y z r" per line (principal frame, m).
void write_xyzr(const std::string& path, const ClumpTemplate& t);
// VTK PolyData: the mesh (triangles, moved to the principal frame) and the spheres (points
// with "radius"; "is_sphere" tells them apart).
void write_clump_vtp(const std::string& path, const ClumpTemplate& t, const Mesh& mesh_frame);
// PNG: three orthographic views of mesh and spheres (gnuplot, headless).
void render_clump_png(const std::string& path, const ClumpTemplate& t, const Mesh& mesh_frame);
// The mesh moved into the template's principal frame.
Mesh to_principal_frame(const Mesh& m, const ClumpTemplate& t);

} // namespace interlock::clumpgen
