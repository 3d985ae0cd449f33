#pragma once
// Fields of seed 002 (Figs. 11-14): particle displacement on a section plane, the contact force
// on a wall against height, and a plate's settlement and tilt.
#include "interlock/postproc/run_file.hpp"

#include <string>
#include <vector>

namespace interlock::postproc {

struct SectionRow {
  int id = 0;
  double x = 0, z = 0, dx = 0, dz = 0; // initial position, displacement, m
  double rot_y = 0;                    // rotation about the section normal (y) since frame 0, rad
};
// Spheres whose initial centre lies within `half` of the plane y = y0.
std::vector<SectionRow> section_displacement(const Frame& f0, const Frame& f, double y0, double half);

struct HeightBin {
  double z = 0, force = 0; // bin centre (m), sum of normal contact force (N)
  int contacts = 0;
};
// Sphere-wall contacts on wall index `wall`, binned by the contact point's z.
std::vector<HeightBin> wall_force_profile(const Frame& f, int wall, double bin);

struct PlateMotion {
  double settlement = 0; // downward displacement of the centroid, m
  double tilt_deg = 0;   // angle between the plate's initial and current normals
};
// A plate made of the spheres of clump `body` (best-fit plane of their centres).
PlateMotion plate_motion(const Frame& f0, const Frame& f, int body);

} // namespace interlock::postproc
