#include "interlock/postproc/porosity.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace interlock::postproc {

PorosityProfile porosity_profile(const std::vector<Vec3>& centre, const std::vector<double>& radius,
                                 const std::vector<std::int8_t>& grid, const PorosityRegion& g, double slice,
                                 double voxel) {
  if (!(slice > 0))
    fail("command line", "--slice", fmt::format("{:g} m", slice), "must be positive");
  if (!(voxel > 0))
    fail("command line", "--voxel", fmt::format("{:g} m", voxel), "must be positive");
  if (voxel > 0.5 * slice)
    fail("command line", "--voxel", fmt::format("{:g} m", voxel),
         fmt::format("coarser than half the slice ({:g} m): each slice needs at least two layers of points", slice));
  if (!(g.x1 > g.x0 && g.y1 > g.y0 && g.z1 > g.z0))
    fail("porosity", "region", fmt::format("x {:g}..{:g}, y {:g}..{:g}, z {:g}..{:g} m", g.x0, g.x1, g.y0, g.y1, g.z0, g.z1),
         "empty");
  // The lattice: n[k] points along each axis, spacing h[k], point a at lo + (a + 1/2) h.
  const double lo[3] = {g.x0, g.y0, g.z0}, hi[3] = {g.x1, g.y1, g.z1};
  long n[3];
  double h[3];
  for (int k = 0; k < 3; ++k) {
    n[k] = std::max(1L, std::lround((hi[k] - lo[k]) / voxel));
    h[k] = (hi[k] - lo[k]) / static_cast<double>(n[k]);
  }
  const double points = static_cast<double>(n[0]) * n[1] * n[2];
  if (points > 2e9)
    fail("command line", "--voxel", fmt::format("{:g} m", voxel), fmt::format("{:.3g} points: a coarser --voxel", points));
  const size_t np = static_cast<size_t>(points);
  // Each sphere marks the points inside it (the aggregate's bit 1, the grid's bit 2).
  std::vector<std::uint8_t> mark(np, 0);
  auto index = [&](long a, long b, long c) { return (static_cast<size_t>(c) * n[1] + b) * n[0] + a; };
  for (size_t i = 0; i < centre.size(); ++i) {
    const double r = radius[i], r2 = r * r;
    long a0[3], a1[3];
    for (int k = 0; k < 3; ++k) { // the points with |coordinate - centre| < r
      a0[k] = std::max(0L, static_cast<long>(std::ceil((centre[i][k] - r - lo[k]) / h[k] - 0.5)));
      a1[k] = std::min(n[k] - 1, static_cast<long>(std::floor((centre[i][k] + r - lo[k]) / h[k] - 0.5)));
    }
    const std::uint8_t bit = grid[i] ? 2 : 1;
    for (long c = a0[2]; c <= a1[2]; ++c) {
      const double dz = lo[2] + (c + 0.5) * h[2] - centre[i][2];
      for (long b = a0[1]; b <= a1[1]; ++b) {
        const double dy = lo[1] + (b + 0.5) * h[1] - centre[i][1], rest = r2 - dz * dz - dy * dy;
        if (rest <= 0)
          continue;
        for (long a = a0[0]; a <= a1[0]; ++a) {
          const double dx = lo[0] + (a + 0.5) * h[0] - centre[i][0];
          if (dx * dx < rest)
            mark[index(a, b, c)] |= bit;
        }
      }
    }
  }
  // Counted by slice, within the cylinder when there is one.
  const double cx = 0.5 * (g.x0 + g.x1), cy = 0.5 * (g.y0 + g.y1), r2cyl = g.radius * g.radius;
  const long slices = std::max(1L, static_cast<long>(std::ceil((g.z1 - g.z0) / slice - 1e-9)));
  std::vector<long> count(slices, 0), agg(slices, 0), grd(slices, 0);
  for (long c = 0; c < n[2]; ++c) {
    const double z = lo[2] + (c + 0.5) * h[2];
    const long s = std::min(slices - 1, static_cast<long>((z - g.z0) / slice));
    for (long b = 0; b < n[1]; ++b) {
      const double y = lo[1] + (b + 0.5) * h[1];
      for (long a = 0; a < n[0]; ++a) {
        const double x = lo[0] + (a + 0.5) * h[0];
        if (g.radius > 0 && (x - cx) * (x - cx) + (y - cy) * (y - cy) > r2cyl)
          continue;
        const std::uint8_t m = mark[index(a, b, c)];
        ++count[s];
        agg[s] += m & 1;
        grd[s] += (m >> 1) & 1;
      }
    }
  }
  PorosityProfile out;
  long solid = 0;
  for (long s = 0; s < slices; ++s) {
    if (count[s] == 0)
      continue; // a last slice thinner than half a voxel holds no point: the profile ends before it
    out.z_lo.push_back(g.z0 + s * slice);
    out.z_hi.push_back(std::min(g.z1, g.z0 + (s + 1) * slice));
    out.solid.push_back(static_cast<double>(agg[s]) / count[s]);
    out.grid_solid.push_back(static_cast<double>(grd[s]) / count[s]);
    solid += agg[s];
    out.points += count[s];
  }
  if (out.points == 0)
    fail("porosity", "region", fmt::format("radius {:g} m", g.radius),
         "holds no lattice point: a larger radius or a finer --voxel");
  out.solid_all = static_cast<double>(solid) / out.points;
  return out;
}

} // namespace interlock::postproc
