#pragma once
// Pairs of spheres closer than a surface-gap cutoff, found with a uniform cell grid (never all
// pairs). Used for bonding in gridgen; the solver has its own Verlet-list broad phase.
#include "interlock/core/specimen.hpp"

#include <cstdint>
#include <vector>

namespace interlock {

// All pairs (i < j) with |x_i - x_j| - r_i - r_j < max_gap, sorted by (i, j).
std::vector<std::array<std::int32_t, 2>> close_pairs(const std::vector<Vec3>& pos,
                                                     const std::vector<double>& radius,
                                                     double max_gap);

} // namespace interlock
