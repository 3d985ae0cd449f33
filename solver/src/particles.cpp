#include "interlock/solver/particles.hpp"

#include <algorithm>
#include <cmath>

namespace interlock::solver {

void Particles::add(const V4& p, double radius, double m, int material_id, int body_id,
                    std::uint8_t f) {
  pos.push_back({p.x, p.y, p.z, radius});
  const bool moved_by_body = body_id >= 0 || (f & kFixed);
  const double inertia = 0.4 * m * radius * radius;
  vel.push_back({0, 0, 0, moved_by_body ? 0.0 : 1.0 / m});
  omega.push_back({0, 0, 0, moved_by_body ? 0.0 : 1.0 / inertia});
  force.push_back({});
  torque.push_back({});
  fext.push_back({});
  rot.push_back({});
  inv_mass_c.push_back((f & kFixed) ? 0.0 : 1.0 / m);
  material.push_back(material_id);
  body.push_back(body_id);
  id.push_back(static_cast<std::int32_t>(id.size()));
  index_of.push_back(id.back());
  flags.push_back(f);
}

namespace {
template <class T> void apply(StateArray<T>& v, const std::vector<std::int32_t>& order) {
  StateArray<T> out(v.size());
  for (size_t k = 0; k < order.size(); ++k)
    out[k] = v[order[k]];
  v.swap(out);
}
} // namespace

void Particles::permute(const std::vector<std::int32_t>& order, int threads) {
  // The arrays are independent: a thread each in turn (the same result on any count).
#pragma omp parallel for num_threads(std::max(1, threads)) schedule(dynamic, 1) if (threads > 1)
  for (int a = 0; a < 12; ++a)
    switch (a) {
    case 0: apply(pos, order); break;
    case 1: apply(vel, order); break;
    case 2: apply(omega, order); break;
    case 3: apply(force, order); break;
    case 4: apply(torque, order); break;
    case 5: apply(fext, order); break;
    case 6: apply(rot, order); break;
    case 7: apply(inv_mass_c, order); break;
    case 8: apply(material, order); break;
    case 9: apply(body, order); break;
    case 10: apply(id, order); break;
    default: apply(flags, order); break;
    }
  refresh_index();
}

void Particles::refresh_index() {
  index_of.assign(id.size(), -1);
  for (size_t i = 0; i < id.size(); ++i)
    index_of[id[i]] = static_cast<std::int32_t>(i);
}

std::vector<std::int32_t> spatial_order(const Particles& p, double cell) {
  const size_t n = p.size();
  std::vector<std::int32_t> order(n);
  if (n == 0)
    return order;
  double lo[3] = {p.pos[0].x, p.pos[0].y, p.pos[0].z};
  double hi[3] = {lo[0], lo[1], lo[2]};
  for (const auto& q : p.pos) {
    lo[0] = std::min(lo[0], q.x), hi[0] = std::max(hi[0], q.x);
    lo[1] = std::min(lo[1], q.y), hi[1] = std::max(hi[1], q.y);
    lo[2] = std::min(lo[2], q.z), hi[2] = std::max(hi[2], q.z);
  }
  long dim[3];
  for (int k = 0; k < 3; ++k)
    dim[k] = std::max(1L, static_cast<long>((hi[k] - lo[k]) / cell) + 1);
  // A clump's members go together, in the cell of their mean position (the clump's integration
  // then reads and writes them in a row); free spheres by their own cell, in index order.
  std::vector<V4> centre;
  for (size_t i = 0; i < n; ++i)
    if (p.body[i] >= 0) {
      if (static_cast<size_t>(p.body[i]) >= centre.size())
        centre.resize(p.body[i] + 1);
      V4& c = centre[p.body[i]];
      c = {c.x + p.pos[i].x, c.y + p.pos[i].y, c.z + p.pos[i].z, c.w + 1};
    }
  auto at = [&](double v, int k) { return std::clamp(static_cast<long>((v - lo[k]) / cell), 0L, dim[k] - 1); };
  std::vector<std::uint64_t> cell_of(n);
  for (size_t i = 0; i < n; ++i) {
    V4 q = p.pos[i];
    if (p.body[i] >= 0) {
      const V4& c = centre[p.body[i]];
      q = {c.x / c.w, c.y / c.w, c.z / c.w, 0};
    }
    cell_of[i] = static_cast<std::uint64_t>((at(q.z, 2) * dim[1] + at(q.y, 1)) * dim[0] + at(q.x, 0));
  }
  // Within a cell: clumps' members by clump, then index; then free spheres by index. Two stable
  // counting sorts give that order (by clump, then by cell); a grid too sparse for a count
  // table per cell sorts the keys instead (the same order).
  std::vector<std::int32_t> by_body(n);
  {
    std::vector<std::int32_t> first(centre.size() + 2, 0); // clumps 0.., then the free spheres
    auto slot = [&](size_t i) { return p.body[i] >= 0 ? static_cast<size_t>(p.body[i]) : centre.size(); };
    for (size_t i = 0; i < n; ++i)
      ++first[slot(i) + 1];
    for (size_t c = 0; c + 1 < first.size(); ++c)
      first[c + 1] += first[c];
    for (size_t i = 0; i < n; ++i)
      by_body[first[slot(i)]++] = static_cast<std::int32_t>(i);
  }
  const double cells = static_cast<double>(dim[0]) * static_cast<double>(dim[1]) * static_cast<double>(dim[2]);
  if (cells <= 8.0 * static_cast<double>(n) + 4096) {
    std::vector<std::int32_t> first(static_cast<size_t>(cells) + 1, 0);
    for (size_t i = 0; i < n; ++i)
      ++first[cell_of[i] + 1];
    for (size_t c = 0; c + 1 < first.size(); ++c)
      first[c + 1] += first[c];
    for (std::int32_t i : by_body)
      order[first[cell_of[i]]++] = i;
  } else {
    std::vector<std::int32_t> rank(n);
    for (size_t k = 0; k < n; ++k)
      rank[by_body[k]] = static_cast<std::int32_t>(k);
    order = by_body;
    std::sort(order.begin(), order.end(), [&](std::int32_t x, std::int32_t y) {
      return cell_of[x] != cell_of[y] ? cell_of[x] < cell_of[y] : rank[x] < rank[y];
    });
  }
  return order;
}

} // namespace interlock::solver
