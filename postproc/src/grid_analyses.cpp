#include "interlock/postproc/grid_analyses.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace interlock::postproc {
namespace {

constexpr double kPi = 3.14159265358979323846;

double dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

void check_frame(const GridTags& g, const Frame& f) {
  if (static_cast<size_t>(g.first_id) + g.tags.size() > f.pos.size())
    fail("postproc", "grid", g.name, "the frame holds fewer spheres than the grid's tags name");
}

// Rib end points from its spheres: centroids of the lowest-u and highest-u stations.
std::pair<Vec3, Vec3> rib_ends(const GridTags& g, const Frame& f, int rib) {
  double umin = 1e9, umax = -1e9;
  for (const auto& t : g.tags)
    if (t.kind == ElementKind::Rib && t.element == rib) {
      umin = std::min(umin, t.u);
      umax = std::max(umax, t.u);
    }
  Vec3 a{}, b{};
  int na = 0, nb = 0;
  for (size_t k = 0; k < g.tags.size(); ++k) {
    const auto& t = g.tags[k];
    if (t.kind != ElementKind::Rib || t.element != rib)
      continue;
    const auto& p = f.pos[g.first_id + k];
    if (t.u <= umin + 1e-9) {
      for (int c = 0; c < 3; ++c)
        a[c] += p[c];
      ++na;
    }
    if (t.u >= umax - 1e-9) {
      for (int c = 0; c < 3; ++c)
        b[c] += p[c];
      ++nb;
    }
  }
  for (int c = 0; c < 3; ++c) {
    a[c] /= std::max(1, na);
    b[c] /= std::max(1, nb);
  }
  return {a, b};
}

std::vector<Vec3> junction_centroids(const GridTags& g, const Frame& f) {
  std::vector<Vec3> c(g.junction_centre.size(), Vec3{0, 0, 0});
  std::vector<int> n(c.size(), 0);
  for (size_t k = 0; k < g.tags.size(); ++k) {
    const auto& t = g.tags[k];
    if (t.kind != ElementKind::Junction || t.layer == Layer::Extra)
      continue;
    for (int d = 0; d < 3; ++d)
      c[t.element][d] += f.pos[g.first_id + k][d];
    ++n[t.element];
  }
  for (size_t j = 0; j < c.size(); ++j)
    for (int d = 0; d < 3; ++d)
      c[j][d] /= std::max(1, n[j]);
  return c;
}

} // namespace

std::vector<RibStrainRow> rib_strain(const GridTags& g, const Frame& f0, const Frame& f, Family family) {
  check_frame(g, f);
  check_frame(g, f0);
  std::vector<RibStrainRow> out;
  const int last = g.first_id + static_cast<int>(g.tags.size());
  for (size_t b = 0; b < f.bids.size(); ++b) {
    const int a = f.bids[b][0], c = f.bids[b][1];
    if (a < g.first_id || c < g.first_id || a >= last || c >= last || f.bbroken[b])
      continue;
    const auto& ta = g.tags[a - g.first_id];
    const auto& tc = g.tags[c - g.first_id];
    if (ta.kind != ElementKind::Rib || tc.kind != ElementKind::Rib || ta.element != tc.element ||
        ta.family != family || ta.lateral != tc.lateral || ta.layer != tc.layer)
      continue; // along-rib bonds within one rib, one row of spheres
    RibStrainRow r;
    r.rib = ta.element;
    r.x0 = 0.5 * (f0.pos[a][0] + f0.pos[c][0]);
    r.u = 0.5 * (ta.u + tc.u);
    r.strain = dist(f.pos[a], f.pos[c]) / dist(f0.pos[a], f0.pos[c]) - 1;
    r.place = ta.edge ? "edge" : "middle";
    out.push_back(r);
  }
  if (out.empty())
    fail("rib-strain", "no along-rib bonds of that family in the frame");
  std::sort(out.begin(), out.end(), [](const auto& p, const auto& q) {
    return p.rib != q.rib ? p.rib < q.rib : p.x0 < q.x0;
  });
  return out;
}

std::vector<JunctionStrainRow> junction_strain(const GridTags& g, const Frame& f0, const Frame& f,
                                               Family family) {
  check_frame(g, f);
  const auto c0 = junction_centroids(g, f0), c = junction_centroids(g, f);
  std::map<long, int> lines;
  std::vector<JunctionStrainRow> out;
  for (size_t r = 0; r < g.ribs.size(); ++r) {
    const auto& rib = g.ribs[r];
    if (rib.family != family || rib.junction_a < 0)
      continue;
    const long yk = std::lround(0.5 * (c0[rib.junction_a][1] + c0[rib.junction_b][1]) * 1e5);
    const int line = lines.emplace(yk, static_cast<int>(lines.size())).first->second;
    JunctionStrainRow row;
    row.rib = static_cast<int>(r);
    row.line = line;
    row.x0 = 0.5 * (c0[rib.junction_a][0] + c0[rib.junction_b][0]);
    row.strain = dist(c[rib.junction_a], c[rib.junction_b]) / dist(c0[rib.junction_a], c0[rib.junction_b]) - 1;
    out.push_back(row);
  }
  if (out.empty())
    fail("junction-strain", "no ribs of that family join two junctions");
  std::sort(out.begin(), out.end(), [](const auto& p, const auto& q) {
    return p.line != q.line ? p.line < q.line : p.x0 < q.x0;
  });
  return out;
}

std::vector<RibRotationRow> rib_rotation(const GridTags& g, const Frame& f0, const Frame& f) {
  check_frame(g, f);
  std::vector<RibRotationRow> out;
  const auto jc0 = junction_centroids(g, f0), jc = junction_centroids(g, f);
  for (size_t r = 0; r < g.ribs.size(); ++r) {
    const auto [a0, b0] = rib_ends(g, f0, static_cast<int>(r));
    const auto [a, b] = rib_ends(g, f, static_cast<int>(r));
    const Vec3 d0{b0[0] - a0[0], b0[1] - a0[1], b0[2] - a0[2]};
    const Vec3 d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    RibRotationRow row;
    row.rib = static_cast<int>(r);
    row.family = g.ribs[r].family;
    row.x0 = 0.5 * (a0[0] + b0[0]);
    row.y0 = 0.5 * (a0[1] + b0[1]);
    double az = (std::atan2(d[1], d[0]) - std::atan2(d0[1], d0[0])) * 180 / kPi;
    while (az > 180)
      az -= 360;
    while (az < -180)
      az += 360;
    row.in_plane_deg = az;
    row.out_of_plane_deg = (std::atan2(d[2], std::hypot(d[0], d[1])) - std::atan2(d0[2], std::hypot(d0[0], d0[1]))) * 180 / kPi;
    // Bending deflection along x off the chord between the rib's junctions (its end stations
    // where it has no junction at an end).
    const auto& rb = g.ribs[r];
    const Vec3 e0a = rb.junction_a >= 0 ? jc0[rb.junction_a] : a0, e0b = rb.junction_b >= 0 ? jc0[rb.junction_b] : b0;
    const Vec3 ea = rb.junction_a >= 0 ? jc[rb.junction_a] : a, eb = rb.junction_b >= 0 ? jc[rb.junction_b] : b;
    const double dxa = ea[0] - e0a[0], dxb = eb[0] - e0b[0];
    const Vec3 c0{e0b[0] - e0a[0], e0b[1] - e0a[1], 0};
    const double len0 = std::hypot(c0[0], c0[1]);
    for (size_t k = 0; k < g.tags.size(); ++k) {
      const auto& t = g.tags[k];
      if (t.kind != ElementKind::Rib || t.element != static_cast<int>(r))
        continue;
      const auto& p0 = f0.pos[g.first_id + k];
      const double s = len0 > 0 ? ((p0[0] - e0a[0]) * c0[0] + (p0[1] - e0a[1]) * c0[1]) / (len0 * len0) : 0;
      const double chord = dxa + s * (dxb - dxa);
      const double dev = (f.pos[g.first_id + k][0] - p0[0]) - chord;
      if (std::abs(dev) > std::abs(row.deflection))
        row.deflection = dev;
    }
    out.push_back(row);
  }
  return out;
}

} // namespace interlock::postproc
