#include "interlock/core/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace interlock {

std::vector<std::array<std::int32_t, 2>> close_pairs(const std::vector<Vec3>& pos,
                                                     const std::vector<double>& radius,
                                                     double max_gap) {
  std::vector<std::array<std::int32_t, 2>> out;
  const size_t n = pos.size();
  if (n < 2)
    return out;
  const double rmax = *std::max_element(radius.begin(), radius.end());
  const double cell = 2 * rmax + max_gap;
  Vec3 lo = pos[0];
  for (const auto& p : pos)
    for (int k = 0; k < 3; ++k)
      lo[k] = std::min(lo[k], p[k]);
  auto coord = [&](const Vec3& p, int k) {
    return static_cast<std::int64_t>(std::floor((p[k] - lo[k]) / cell));
  };
  auto key = [](std::int64_t a, std::int64_t b, std::int64_t c) {
    // Coordinates are >= -1 (lo is the minimum); shift to non-negative 21-bit fields.
    return ((a + 1) << 42) | ((b + 1) << 21) | (c + 1);
  };
  std::unordered_map<std::int64_t, std::vector<std::int32_t>> cells;
  cells.reserve(n);
  for (size_t i = 0; i < n; ++i)
    cells[key(coord(pos[i], 0), coord(pos[i], 1), coord(pos[i], 2))].push_back(
        static_cast<std::int32_t>(i));
  for (size_t i = 0; i < n; ++i) {
    const auto cx = coord(pos[i], 0), cy = coord(pos[i], 1), cz = coord(pos[i], 2);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end())
            continue;
          for (std::int32_t j : it->second) {
            if (static_cast<size_t>(j) <= i)
              continue;
            const double ex = pos[j][0] - pos[i][0], ey = pos[j][1] - pos[i][1],
                         ez = pos[j][2] - pos[i][2];
            const double d = std::sqrt(ex * ex + ey * ey + ez * ez);
            if (d - radius[i] - radius[j] < max_gap)
              out.push_back({static_cast<std::int32_t>(i), j});
          }
        }
  }
  std::sort(out.begin(), out.end());
  return out;
}

} // namespace interlock
