#include "interlock/gridgen/checks.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numeric>

namespace interlock::gridgen {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Axis {
  Vec3 o, e, lat;
  double length;
};

Axis rib_axis(const Rib& r) {
  Axis a;
  a.o = r.start;
  const double dx = r.end[0] - r.start[0], dy = r.end[1] - r.start[1];
  a.length = std::hypot(dx, dy);
  a.e = {dx / a.length, dy / a.length, 0};
  a.lat = {-a.e[1], a.e[0], 0};
  return a;
}

double along(const Axis& a, const Vec3& p) {
  return (p[0] - a.o[0]) * a.e[0] + (p[1] - a.o[1]) * a.e[1];
}
double lateral(const Axis& a, const Vec3& p) {
  return (p[0] - a.o[0]) * a.lat[0] + (p[1] - a.o[1]) * a.lat[1];
}

// Bonds of a rib (rib-rib and rib-junction) and of its end junctions.
std::vector<int> bonds_of_rib(const Layout& l, const Specimen& sp, int rib, bool with_junctions) {
  std::vector<int> out;
  const Rib& r = l.ribs[rib];
  const auto& t = sp.spheres.tag;
  for (size_t b = 0; b < sp.bonds.size(); ++b) {
    const auto& ta = t[sp.bonds.pair[b][0]];
    const auto& tb = t[sp.bonds.pair[b][1]];
    const bool rib_a = ta.kind == ElementKind::Rib && ta.element == rib;
    const bool rib_b = tb.kind == ElementKind::Rib && tb.element == rib;
    bool mine = rib_a || rib_b;
    if (!mine && with_junctions && ta.kind == ElementKind::Junction &&
        tb.kind == ElementKind::Junction && ta.element == tb.element)
      mine = ta.element == r.junction_a || ta.element == r.junction_b;
    if (mine)
      out.push_back(static_cast<int>(b));
  }
  return out;
}

double bond_radius(const Specimen& sp, int b) {
  const auto& pr = sp.bonds.pair[b];
  const auto& bp = sp.bond_params[static_cast<int>(sp.bonds.cls[b])];
  return bp.lambda_r * std::min(sp.spheres.radius[pr[0]], sp.spheres.radius[pr[1]]);
}

int find(std::vector<int>& p, int i) {
  while (p[i] != i)
    i = p[i] = p[p[i]];
  return i;
}

double nominal_spacing(const GridSpec& g, Family f) {
  if (g.type == GridType::Triaxial)
    return g.rib_pitch();
  return f == Family::MD ? g.pitch_cmd : g.pitch_md;
}

double nominal_length(const GridSpec& g, Family f) {
  if (g.type == GridType::Triaxial)
    return g.side;
  return f == Family::MD ? g.pitch_md : g.pitch_cmd;
}

BondClass along_class(Family f) {
  return f == Family::MD ? BondClass::AlongMD
                         : f == Family::CMD ? BondClass::AlongCMD : BondClass::AlongDiag;
}

} // namespace

Section rib_section(const GridSpec& g, const Layout& l, const Specimen& sp, int rib, double s) {
  Section sec;
  const Axis ax = rib_axis(l.ribs[rib]);
  for (int b : bonds_of_rib(l, sp, rib, false)) {
    const auto& pa = sp.spheres.pos[sp.bonds.pair[b][0]];
    const auto& pb = sp.spheres.pos[sp.bonds.pair[b][1]];
    if ((along(ax, pa) - s) * (along(ax, pb) - s) >= 0)
      continue;
    const double R = bond_radius(sp, b);
    const double A = kPi * R * R, I0 = kPi * R * R * R * R / 4;
    const double y = (lateral(ax, pa) + lateral(ax, pb)) / 2, z = (pa[2] + pb[2]) / 2;
    sec.area += A;
    sec.i_in += I0 + A * y * y;
    sec.i_out += I0 + A * z * z;
  }
  const double h = junction_half(g);
  const double xi = std::clamp((s - h) / (ax.length - 2 * h), 0.0, 1.0);
  const double w = rib_width(g, xi), t = g.rib_t;
  sec.area_nom = w * t;
  sec.i_in_nom = t * w * w * w / 12;
  sec.i_out_nom = w * t * t * t / 12;
  return sec;
}

double rib_axial_rigidity(const Layout& l, const Specimen& sp, int rib) {
  const Axis ax = rib_axis(l.ribs[rib]);
  const auto bonds = bonds_of_rib(l, sp, rib, true);
  std::vector<double> cuts{0.0, ax.length};
  for (int b : bonds)
    for (int k = 0; k < 2; ++k) {
      const double s = along(ax, sp.spheres.pos[sp.bonds.pair[b][k]]);
      if (s > 0 && s < ax.length)
        cuts.push_back(s);
    }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(),
                         [](double a, double b) { return std::abs(a - b) < 1e-12; }),
             cuts.end());
  double compliance = 0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double s = 0.5 * (cuts[k] + cuts[k + 1]);
    double ea = 0;
    for (int b : bonds) {
      const auto& pr = sp.bonds.pair[b];
      const auto& pa = sp.spheres.pos[pr[0]];
      const auto& pb = sp.spheres.pos[pr[1]];
      const double sa = along(ax, pa), sb = along(ax, pb);
      if ((sa - s) * (sb - s) >= 0)
        continue;
      const double R = bond_radius(sp, b);
      const double L = sp.spheres.radius[pr[0]] + sp.spheres.radius[pr[1]];
      const double kn = sp.bond_params[static_cast<int>(sp.bonds.cls[b])].emod * kPi * R * R / L;
      const double d0 = sp.bonds.d0[b];
      const double c = std::abs(sb - sa) / d0;
      ea += kn * d0 * c * c * c;
    }
    if (ea <= 0)
      return 0.0;
    compliance += (cuts[k + 1] - cuts[k]) / ea;
  }
  return ax.length / compliance;
}

double rib_axial_rigidity_nominal(const GridSpec& g, const Layout& l, int rib) {
  const Rib& r = l.ribs[rib];
  const Axis ax = rib_axis(r);
  const double h = junction_half(g);
  const double e_rib = g.bonds[static_cast<int>(along_class(r.family))].emod;
  const double e_jun = g.bonds[static_cast<int>(BondClass::Junction)].emod;
  const double w_jun = g.junction_size;
  double compliance = 2 * h / (e_jun * w_jun * g.junction_t);
  const double Lf = ax.length - 2 * h;
  constexpr int K = 400;
  for (int k = 0; k < K; ++k)
    compliance += (Lf / K) / (e_rib * rib_width(g, (k + 0.5) / K) * g.rib_t);
  return ax.length / compliance;
}

double open_area_ratio(const GridSpec& g, const Layout& l, const Spheres& s, double pixel) {
  // An interior periodic cell centred on the junction nearest the specimen centre:
  // biaxial pitch_md x pitch_cmd; triaxial 2h x a (four triangles).
  double cx = 0, cy = 0;
  for (const auto& j : l.junctions) {
    cx += j.centre[0] / l.junctions.size();
    cy += j.centre[1] / l.junctions.size();
  }
  size_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < l.junctions.size(); ++j) {
    const double d = std::hypot(l.junctions[j].centre[0] - cx, l.junctions[j].centre[1] - cy);
    if (d < bd) {
      bd = d;
      best = j;
    }
  }
  const bool bi = g.type == GridType::Biaxial;
  const double wx = bi ? g.pitch_md : 2 * g.rib_pitch(), wy = bi ? g.pitch_cmd : g.side;
  const double x0 = l.junctions[best].centre[0] - wx / 2, y0 = l.junctions[best].centre[1] - wy / 2;
  const int nx = static_cast<int>(std::ceil(wx / pixel)), ny = static_cast<int>(std::ceil(wy / pixel));
  const double px = wx / nx, py = wy / ny;
  std::vector<char> solid(static_cast<size_t>(nx) * ny, 0);
  for (size_t i = 0; i < s.size(); ++i) {
    const double r = s.radius[i], x = s.pos[i][0], y = s.pos[i][1];
    if (x + r < x0 || x - r > x0 + wx || y + r < y0 || y - r > y0 + wy)
      continue;
    const int ia = std::max(0, static_cast<int>((x - r - x0) / px));
    const int ib = std::min(nx - 1, static_cast<int>((x + r - x0) / px));
    const int ja = std::max(0, static_cast<int>((y - r - y0) / py));
    const int jb = std::min(ny - 1, static_cast<int>((y + r - y0) / py));
    for (int a = ia; a <= ib; ++a)
      for (int b = ja; b <= jb; ++b) {
        const double qx = x0 + (a + 0.5) * px - x, qy = y0 + (b + 0.5) * py - y;
        if (qx * qx + qy * qy <= r * r)
          solid[static_cast<size_t>(a) * ny + b] = 1;
      }
  }
  const double covered = std::accumulate(solid.begin(), solid.end(), 0.0);
  return 1.0 - covered / solid.size();
}

Checks run_checks(const GridSpec& g, const Layout& l, const Specimen& sp) {
  Checks c;
  const auto& S = sp.spheres;
  const size_t n = S.size();
  c.emplace_back("spheres [-]", static_cast<double>(n));
  c.emplace_back("bonds [-]", static_cast<double>(sp.bonds.size()));
  std::array<int, kBondClassCount> per{};
  for (auto k : sp.bonds.cls)
    ++per[static_cast<int>(k)];
  for (int k = 0; k < kBondClassCount; ++k)
    c.emplace_back(fmt::format("bonds.{} [-]", bond_class_key(static_cast<BondClass>(k))), per[k]);
  c.emplace_back("junctions [-]", static_cast<double>(l.junctions.size()));
  c.emplace_back("ribs [-]", static_cast<double>(l.ribs.size()));
  c.emplace_back("apertures [-]", l.apertures);
  size_t in_apertures = 0;
  for (const auto& t : S.tag)
    in_apertures += t.clamp ? 0 : 1;
  c.emplace_back("spheres_per_aperture [-]",
                 l.apertures ? static_cast<double>(in_apertures) / l.apertures : 0.0);

  // Connectivity and isolated spheres.
  std::vector<int> parent(n), degree(n, 0);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<double> min_gap(n, std::numeric_limits<double>::infinity());
  for (size_t b = 0; b < sp.bonds.size(); ++b) {
    const auto [i, j] = sp.bonds.pair[b];
    parent[find(parent, i)] = find(parent, j);
    ++degree[i];
    ++degree[j];
    const double gap = sp.bonds.d0[b] - S.radius[i] - S.radius[j];
    min_gap[i] = std::min(min_gap[i], gap);
    min_gap[j] = std::min(min_gap[j], gap);
  }
  size_t components = 0, isolated = 0;
  double largest_gap = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    components += find(parent, static_cast<int>(i)) == static_cast<int>(i);
    isolated += degree[i] == 0;
    if (S.tag[i].kind == ElementKind::Rib && degree[i] > 0)
      largest_gap = std::max(largest_gap, min_gap[i]);
  }
  c.emplace_back("components [-]", static_cast<double>(components));
  c.emplace_back("isolated_spheres [-]", static_cast<double>(isolated));
  c.emplace_back("largest_rib_gap [m]", largest_gap);

  // Pitch from the junction sphere centroids.
  std::vector<Vec3> centroid(l.junctions.size(), Vec3{0, 0, 0});
  std::vector<int> count(l.junctions.size(), 0);
  for (size_t i = 0; i < n; ++i)
    if (S.tag[i].kind == ElementKind::Junction && S.tag[i].layer != Layer::Extra) {
      for (int k = 0; k < 3; ++k)
        centroid[S.tag[i].element][k] += S.pos[i][k];
      ++count[S.tag[i].element];
    }
  for (size_t j = 0; j < centroid.size(); ++j)
    for (int k = 0; k < 3; ++k)
      centroid[j][k] /= std::max(1, count[j]);
  double pitch_err = 0;
  for (const auto& r : l.ribs) {
    if (r.junction_a < 0)
      continue;
    const auto& a = centroid[r.junction_a];
    const auto& b = centroid[r.junction_b];
    const double d = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    const double nom = nominal_length(g, r.family);
    pitch_err = std::max(pitch_err, std::abs(d - nom) / nom);
  }
  c.emplace_back("pitch_error_max [-]", pitch_err);
  // Rib pitch: spacing of junction columns (parallel CMD ribs); hexagon pitch: two columns.
  double xmin = centroid[0][0], xmax = xmin;
  for (const auto& q : centroid) {
    xmin = std::min(xmin, q[0]);
    xmax = std::max(xmax, q[0]);
  }
  const double rib_pitch = (xmax - xmin) / g.n_md;
  c.emplace_back("rib_pitch [m]", rib_pitch);
  if (g.type == GridType::Triaxial) {
    // Across-flats width of the hexagon of six triangles around a node: the distance between
    // the CMD ribs of the columns on either side of it.
    double hex = 0;
    for (size_t j = 0; j < l.junctions.size(); ++j) {
      const int i = l.node_ij[j][0];
      if (i < 1 || i >= g.n_md)
        continue;
      double left = -1, right = -1;
      for (size_t k = 0; k < l.junctions.size(); ++k) {
        if (l.node_ij[k][0] == i - 1)
          left = centroid[k][0];
        if (l.node_ij[k][0] == i + 1)
          right = centroid[k][0];
      }
      hex = right - left;
      break;
    }
    c.emplace_back("hexagon_pitch [m]", hex);
  }

  // Open area and mass per area.
  c.emplace_back("open_area_ratio [-]", open_area_ratio(g, l, S, 1e-4));
  const double wbar = (g.rib_w_junction + g.rib_w_mid) / 2;
  double cell_area, cell_solid_plan, cell_solid_vol;
  if (g.type == GridType::Biaxial) {
    const double js = g.junction_size;
    cell_area = g.pitch_md * g.pitch_cmd;
    cell_solid_plan = js * js + (g.pitch_md - js + g.pitch_cmd - js) * wbar;
    cell_solid_vol = js * js * g.junction_t + (g.pitch_md - js + g.pitch_cmd - js) * wbar * g.rib_t;
  } else {
    const double D = g.junction_size, node = kPi * D * D / 4;
    cell_area = 2 * g.rib_pitch() * g.side;
    cell_solid_plan = 2 * node + 6 * (g.side - D) * wbar;
    cell_solid_vol = 2 * node * g.junction_t + 6 * (g.side - D) * wbar * g.rib_t;
  }
  c.emplace_back("open_area_ratio_nominal [-]", 1 - cell_solid_plan / cell_area);
  double vol = 0;
  for (size_t i = 0; i < n; ++i)
    if (!S.tag[i].clamp)
      vol += 4.0 / 3.0 * kPi * std::pow(S.radius[i], 3);
  c.emplace_back("mass_per_area [kg/m2]", g.material.density * vol / l.plan_area);
  c.emplace_back("mass_per_area_nominal [kg/m2]", g.material.density * cell_solid_vol / cell_area);

  // Sections and stiffness per family, averaged over the ribs that join two junctions.
  for (Family f : {Family::MD, Family::CMD, Family::DiagA, Family::DiagB}) {
    std::vector<int> ribs;
    for (int r = 0; r < static_cast<int>(l.ribs.size()); ++r)
      if (l.ribs[r].family == f && l.ribs[r].junction_a >= 0)
        ribs.push_back(r);
    if (ribs.empty())
      continue;
    const std::string F = family_name(f);
    const int rep = ribs[ribs.size() / 2];
    const double len = rib_axis(l.ribs[rep]).length;
    // Mid-rib cut, shifted by half a sphere radius so that it never runs through a station.
    const double r_mid = g.rib_w_mid / (2 * g.across);
    const Section mid = rib_section(g, l, sp, rep, len / 2 + r_mid / 2);
    // Junction-end cut: between the rib's first two stations.
    std::vector<double> st;
    const Axis ax = rib_axis(l.ribs[rep]);
    for (size_t i = 0; i < n; ++i)
      if (S.tag[i].kind == ElementKind::Rib && S.tag[i].element == rep)
        st.push_back(along(ax, S.pos[i]));
    std::sort(st.begin(), st.end());
    st.erase(std::unique(st.begin(), st.end(),
                         [](double a, double b) { return std::abs(a - b) < 1e-9; }),
             st.end());
    const double s_j = st.size() >= 2 ? (st[0] + st[1]) / 2 : junction_half(g);
    const Section jun = rib_section(g, l, sp, rep, s_j);
    for (const auto& [where, sec] : {std::pair{"mid", mid}, std::pair{"junction", jun}}) {
      c.emplace_back(fmt::format("section.{}.{}.area [m2]", F, where), sec.area);
      c.emplace_back(fmt::format("section.{}.{}.area_nominal [m2]", F, where), sec.area_nom);
      c.emplace_back(fmt::format("section.{}.{}.I_in_plane [m4]", F, where), sec.i_in);
      c.emplace_back(fmt::format("section.{}.{}.I_in_plane_nominal [m4]", F, where), sec.i_in_nom);
      c.emplace_back(fmt::format("section.{}.{}.I_out_of_plane [m4]", F, where), sec.i_out);
      c.emplace_back(fmt::format("section.{}.{}.I_out_of_plane_nominal [m4]", F, where),
                     sec.i_out_nom);
    }
    double ea = 0, ea_nom = 0;
    for (int r : ribs) {
      ea += rib_axial_rigidity(l, sp, r) / ribs.size();
      ea_nom += rib_axial_rigidity_nominal(g, l, r) / ribs.size();
    }
    const double spacing = nominal_spacing(g, f);
    c.emplace_back(fmt::format("rib_EA.{} [N]", F), ea);
    c.emplace_back(fmt::format("stiffness.{} [N/m]", F), ea / spacing);
    c.emplace_back(fmt::format("stiffness.{}.nominal [N/m]", F), ea_nom / spacing);
  }

  const std::string where = "gridgen checks";
  if (components != 1)
    fail(where, "components", std::to_string(components),
         "the grid is not one connected piece (raise --bond-gap or check the rib profile)");
  if (isolated != 0)
    fail(where, "isolated_spheres", std::to_string(isolated), "spheres without any bond");
  if (pitch_err > 1e-6)
    fail(where, "pitch_error_max", fmt::format("{:g}", pitch_err), "junctions off their pitch");
  return c;
}

std::string format_checks(const Checks& checks) {
  std::string out;
  for (const auto& [name, v] : checks) {
    std::string label = name, unit;
    double x = v;
    const auto p = name.rfind(" [");
    if (p != std::string::npos) {
      label = name.substr(0, p);
      unit = name.substr(p + 2, name.size() - p - 3);
    }
    if (unit == "m") { x *= 1e3; unit = "mm"; }
    else if (unit == "m2") { x *= 1e6; unit = "mm2"; }
    else if (unit == "m4") { x *= 1e12; unit = "mm4"; }
    else if (unit == "N/m") { x *= 1e-3; unit = "kN/m"; }
    else if (unit == "N") { x *= 1e-3; unit = "kN"; }
    else if (unit == "-") { unit = ""; }
    out += fmt::format("  {:<44} {:>14.6g} {}\n", label, x, unit);
  }
  return out;
}

} // namespace interlock::gridgen
