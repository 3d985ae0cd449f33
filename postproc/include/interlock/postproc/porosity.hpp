#pragma once
// Solid fraction (and porosity) of a specimen in horizontal slices: is it as dense by the grid,
// the walls and the surface as in its middle? The solid is the union of the spheres (a clump's
// overlapping members counted once, as the report's clump solid fraction), measured by testing
// a regular lattice of points (spacing `voxel`, one point at each voxel's centre) against the
// spheres; aggregate and grid spheres apart.
#include "interlock/core/specimen.hpp"

#include <cstdint>
#include <vector>

namespace interlock::postproc {

struct PorosityRegion {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0, z0 = 0, z1 = 0; // m; a box
  double radius = 0; // m; > 0: the cylinder of this radius about the box's centre line (x, y)
};

struct PorosityProfile {
  std::vector<double> z_lo, z_hi; // m
  std::vector<double> solid, grid_solid; // aggregate's and grid's volume fraction of the slice
  double solid_all = 0;             // the aggregate's over the whole region
  long points = 0;                  // lattice points tested
};

// `grid[i]` != 0 marks a grid sphere. Slices of thickness `slice` from region.z0 up (the last
// one ends at region.z1). Throws Error on an empty region, a non-positive slice or voxel, or a
// voxel coarser than half a slice.
PorosityProfile porosity_profile(const std::vector<Vec3>& centre, const std::vector<double>& radius,
                                 const std::vector<std::int8_t>& grid, const PorosityRegion& region, double slice,
                                 double voxel);

} // namespace interlock::postproc
