#pragma once
// What the seeds measure on the grid (seed 000 Figs. 6-7, seed 001 Fig. 11), from the tags a
// run carries: local bond strain along longitudinal ribs at rib middles and rib edges, mean
// strain between consecutive junctions, rib rotations and transverse-rib bending deflection.
// Strains and rotations compare a frame with the run's first frame.
#include "interlock/postproc/run_file.hpp"

#include <string>
#include <vector>

namespace interlock::postproc {

struct RibStrainRow {
  int rib = 0;
  double x0 = 0, u = 0, strain = 0;
  std::string place; // "middle", "edge" or "across" (bonds joining edge and middle)
};
// Along-rib bonds of ribs of `family` (MD by default): strain = |x_b - x_a| / |x_b0 - x_a0| - 1.
std::vector<RibStrainRow> rib_strain(const GridTags& g, const Frame& f0, const Frame& f, Family family);

struct JunctionStrainRow {
  int rib = 0, line = 0;   // rib, and the row of junctions it belongs to (by y)
  double x0 = 0, strain = 0;
};
// Mean strain of each rib of `family` between its junction centres (junction displacement =
// mean displacement of its spheres), ordered from the lowest x (loaded end) up.
std::vector<JunctionStrainRow> junction_strain(const GridTags& g, const Frame& f0, const Frame& f,
                                               Family family);

struct RibRotationRow {
  int rib = 0;
  Family family = Family::None;
  double x0 = 0, y0 = 0;
  double in_plane_deg = 0, out_of_plane_deg = 0; // change of the rib axis' azimuth / elevation
  double deflection = 0; // largest displacement along x of the rib's spheres off the chord between its ends, m
};
std::vector<RibRotationRow> rib_rotation(const GridTags& g, const Frame& f0, const Frame& f);

} // namespace interlock::postproc
