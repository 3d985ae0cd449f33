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
template <class T> void apply(std::vector<T>& v, const std::vector<std::int32_t>& order) {
  std::vector<T> out(v.size());
  for (size_t k = 0; k < order.size(); ++k)
    out[k] = v[order[k]];
  v.swap(out);
}
} // namespace

void Particles::permute(const std::vector<std::int32_t>& order) {
  apply(pos, order);
  apply(vel, order);
  apply(omega, order);
  apply(force, order);
  apply(torque, order);
  apply(fext, order);
  apply(rot, order);
  apply(inv_mass_c, order);
  apply(material, order);
  apply(body, order);
  apply(id, order);
  apply(flags, order);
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
  struct Key {
    std::uint64_t cell, group;
    bool operator<(const Key& o) const { return cell != o.cell ? cell < o.cell : group < o.group; }
  };
  std::vector<Key> key(n);
  for (size_t i = 0; i < n; ++i) {
    V4 q = p.pos[i];
    std::uint64_t group = (std::uint64_t{1} << 63) | i;
    if (p.body[i] >= 0) {
      const V4& c = centre[p.body[i]];
      q = {c.x / c.w, c.y / c.w, c.z / c.w, 0};
      group = (static_cast<std::uint64_t>(p.body[i]) << 32) | i;
    }
    auto at = [&](double v, int k) {
      return std::clamp(static_cast<long>((v - lo[k]) / cell), 0L, dim[k] - 1);
    };
    key[i] = {static_cast<std::uint64_t>((at(q.z, 2) * dim[1] + at(q.y, 1)) * dim[0] + at(q.x, 0)), group};
  }
  std::sort(key.begin(), key.end());
  for (size_t k = 0; k < n; ++k)
    order[k] = static_cast<std::int32_t>(key[k].group & 0xffffffffu);
  return order;
}

} // namespace interlock::solver
