#include "interlock/core/neighbours.hpp"
#include "interlock/gridgen/generate.hpp"

#include <cmath>

namespace interlock::gridgen {
namespace {

bool may_bond(const Layout& l, const SphereTags& a, const SphereTags& b) {
  if (a.kind == b.kind)
    return a.element == b.element;
  const SphereTags& rib = a.kind == ElementKind::Rib ? a : b;
  const SphereTags& jun = a.kind == ElementKind::Rib ? b : a;
  const Rib& r = l.ribs[rib.element];
  return r.junction_a == jun.element || r.junction_b == jun.element;
}

} // namespace

BondClass classify_bond(const Layout& l, const Spheres& s, int a, int b) {
  const auto& ta = s.tag[a];
  const auto& tb = s.tag[b];
  if (ta.kind == ElementKind::Junction && tb.kind == ElementKind::Junction)
    return BondClass::Junction;
  const Rib& rib = l.ribs[ta.kind == ElementKind::Rib ? ta.element : tb.element];
  double e[3] = {rib.end[0] - rib.start[0], rib.end[1] - rib.start[1], 0.0};
  const double le = std::hypot(e[0], e[1]);
  e[0] /= le;
  e[1] /= le;
  const double d[3] = {s.pos[b][0] - s.pos[a][0], s.pos[b][1] - s.pos[a][1],
                       s.pos[b][2] - s.pos[a][2]};
  const double along = std::abs(d[0] * e[0] + d[1] * e[1]);
  const double across = std::abs(-d[0] * e[1] + d[1] * e[0]);
  const double vertical = std::abs(d[2]);
  if (vertical > along && vertical > across)
    return BondClass::Vertical;
  if (across > along)
    return BondClass::CrossRib;
  switch (rib.family) {
  case Family::MD: return BondClass::AlongMD;
  case Family::CMD: return BondClass::AlongCMD;
  default: return BondClass::AlongDiag;
  }
}

Bonds make_bonds(const GridSpec& g, const Layout& l, const Spheres& s) {
  Bonds out;
  for (const auto& p : close_pairs(s.pos, s.radius, g.bond_gap)) {
    if (!may_bond(l, s.tag[p[0]], s.tag[p[1]]))
      continue;
    const auto& a = s.pos[p[0]];
    const auto& b = s.pos[p[1]];
    out.pair.push_back(p);
    out.cls.push_back(classify_bond(l, s, p[0], p[1]));
    out.d0.push_back(std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
  }
  return out;
}

} // namespace interlock::gridgen
