#include "interlock/clumpgen/mesh_query.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <algorithm>
#include <cmath>

namespace interlock::clumpgen {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
} // namespace

struct MeshQuery::Impl {
  std::vector<Triangle> tris;
  Tree tree;
};

MeshQuery::MeshQuery(const Mesh& m) : impl_(std::make_unique<Impl>()) {
  impl_->tris.reserve(m.f.size());
  lo_ = hi_ = m.v[0];
  for (const auto& p : m.v)
    for (int k = 0; k < 3; ++k) {
      lo_[k] = std::min(lo_[k], p[k]);
      hi_[k] = std::max(hi_[k], p[k]);
    }
  for (const auto& t : m.f) {
    const auto &a = m.v[t[0]], &b = m.v[t[1]], &c = m.v[t[2]];
    impl_->tris.emplace_back(Point(a[0], a[1], a[2]), Point(b[0], b[1], b[2]), Point(c[0], c[1], c[2]));
  }
  impl_->tree.insert(impl_->tris.begin(), impl_->tris.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

MeshQuery::~MeshQuery() = default;

Vec3 MeshQuery::closest(const Vec3& p) const {
  const Point q = impl_->tree.closest_point(Point(p[0], p[1], p[2]));
  return {q.x(), q.y(), q.z()};
}

double MeshQuery::distance(const Vec3& p) const {
  return std::sqrt(CGAL::to_double(impl_->tree.squared_distance(Point(p[0], p[1], p[2]))));
}

std::vector<std::pair<double, double>> MeshQuery::inside_along_x(double y, double z) const {
  const double span = hi_[0] - lo_[0];
  const K::Segment_3 seg(Point(lo_[0] - span, y, z), Point(hi_[0] + span, y, z));
  std::vector<Tree::Intersection_and_primitive_id<K::Segment_3>::Type> hits;
  impl_->tree.all_intersections(seg, std::back_inserter(hits));
  std::vector<double> xs;
  for (const auto& h : hits)
    if (const Point* q = boost::get<Point>(&h.first))
      xs.push_back(q->x());
    else if (const K::Segment_3* s = boost::get<K::Segment_3>(&h.first)) {
      xs.push_back(s->source().x()); // the line runs in a face: count its ends
      xs.push_back(s->target().x());
    }
  std::sort(xs.begin(), xs.end());
  // A line through an edge or vertex hits two or more faces at one point: count it once.
  const double tol = 1e-12 * std::max(1.0, span);
  std::vector<double> u;
  for (double x : xs)
    if (u.empty() || x - u.back() > tol)
      u.push_back(x);
  std::vector<std::pair<double, double>> out;
  for (size_t k = 0; k + 1 < u.size(); k += 2)
    out.emplace_back(u[k], u[k + 1]);
  return out;
}

bool MeshQuery::inside(const Vec3& p) const {
  for (const auto& [a, b] : inside_along_x(p[1], p[2]))
    if (p[0] >= a && p[0] <= b)
      return true;
  return false;
}

} // namespace interlock::clumpgen
