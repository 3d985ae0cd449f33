#include "interlock/solver/protocols/prep.hpp"

#include "interlock/core/error.hpp"
#include "interlock/solver/placement.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <set>

namespace interlock::solver::prep {
namespace {
constexpr double kPi = 3.14159265358979323846;
} // namespace

std::vector<double> draw_diameters(const Grading& g, double solid_volume, std::mt19937_64& rng) {
  // Mass uniform in x = ln d on [a, b]: the number density is proportional to exp(-3x); its
  // inverse distribution function is closed-form.
  const double a = std::log(g.dmin()), b = std::log(g.dmax());
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> d;
  double v = 0;
  while (v < solid_volume) {
    const double x = b > a ? a - std::log(1 - u(rng) * (1 - std::exp(-3 * (b - a)))) / 3 : a;
    d.push_back(std::exp(x));
    v += kPi / 6 * d.back() * d.back() * d.back();
  }
  return d;
}

void declare_specimen(ParamSet& p) {
  p.text("library", "clumps.h5", "clump library from clumpgen (templates are scaled to the grading)");
  p.text("agg_material", "agg", "material of the aggregate (its density is the solid density)");
  p.text("wall_material", "wall", "material of the box walls and plates");
  p.real("d50", "16.8", Dim::Length, "mm", 0, kInf, true,
         "median equivalent-sphere diameter by mass (seeds 000/001: 16.8 mm)");
  p.real("cu", "1.5", Dim::None, "", 1, 100, false,
         "coefficient of uniformity D60/D10 (log-linear grading between D50/Cu and D50 Cu)");
  p.real("porosity0", "0.55", Dim::None, "", 0.2, 0.95, false,
         "initial porosity of the filled region (seed 001: 0.55); the region grows upwards if the "
         "particles do not fit");
  p.real("dry_density", "1600.5", Dim::Density, "kg/m3", 0, kInf, false,
         "target dry density after compaction (seeds 000/001: 1600.5; 0: deposit only)");
  p.integer("seed", 1, 0, 2147483647, "packing seed (sizes, positions, orientations, templates)");
  p.real("deposit_time", "1", Dim::Time, "s", 0, kInf, true, "longest deposition under gravity");
  p.real("settle_time", "0.5", Dim::Time, "s", 0, kInf, true, "longest settling in each equilibrium stage");
  p.real("compact_speed", "0.1", Dim::Velocity, "m/s", 0, kInf, true,
         "compaction plate speed (these times and speeds are at the real density: with density "
         "scaling f, times are multiplied and speeds divided by sqrt(f))");
  p.real("compact_cap", "100", Dim::Stress, "kPa", 0, kInf, true,
         "the compaction plate pauses while its stress is above this (the stage ends at the target "
         "density or at its time; reported)");
  p.real("ubf", "0.05", Dim::None, "", 0, 1, true,
         "equilibrium: mean unbalanced force / mean contact force below this");
  p.real("prep_mu_factor", "1", Dim::None, "", 0, 1, false,
         "aggregate friction (sliding and rolling) during deposition and compaction, as a fraction of "
         "its own (PFC practice to reach a dense state); restored afterwards");
  p.choice("protective_walls_off", "after_compaction", {"after_compaction", "before_compaction"},
           "in a two-layer specimen, when the walls around the interface go: after the upper layer's "
           "compaction (seed 002: both layers end flat at the walls) or before it (the compaction "
           "presses the upper particles into the grid's apertures and the lower layer's surface)");
  p.choice("grid_embed", "walls", {"walls", "grow"},
           "how a grid goes into a two-layer specimen: walls (seed 002: laid on the lower layer between two "
           "protective walls, the upper layer poured on it) or grow (the specimen prepared as the aggregate "
           "alone, then the grid's spheres grown from 2 % of their radii to their own inside it under the "
           "test's loads, the servo plate's normal stress or the confinement, the aggregate making room; direct "
           "shear and triaxial, not the pullout box, whose front slot the grid passes from the start)");
  p.real("grow_time", "0", Dim::Time, "s", 0, kInf, false,
         "grid_embed = grow: the growth's duration at the real density (0: settle_time)");
}

SpecimenKeys read_specimen_keys(const Setup& st, const Scene& sc) {
  const ParamSet& p = sc.protocol_params;
  SpecimenKeys k;
  k.library = p.get_text("library");
  k.agg_material = p.get_text("agg_material");
  k.wall_material = p.get_text("wall_material");
  k.grading = {p.get_real("d50"), p.get_real("cu")};
  k.porosity0 = p.get_real("porosity0");
  k.dry_density = p.get_real("dry_density");
  k.solid_density = st.density[st.material_id(k.agg_material, sc.path + " [protocol] agg_material")];
  st.material_id(k.wall_material, sc.path + " [protocol] wall_material");
  if (k.dry_density >= k.solid_density)
    fail(sc.path + " [protocol]", "dry_density", p.value_text("dry_density"),
         fmt::format("must be below the solid density {} kg/m3", k.solid_density));
  // With density scaling f every motion under gravity is sqrt(f) slower: the preparation's times
  // and speeds are stated at the real density and scaled here.
  const double sf = std::sqrt(st.density_scaling);
  k.deposit_time = p.get_real("deposit_time") * sf;
  k.settle_time = p.get_real("settle_time") * sf;
  k.compact_speed = p.get_real("compact_speed") / sf;
  k.compact_cap = p.get_real("compact_cap");
  k.ubf = p.get_real("ubf");
  k.prep_mu_factor = p.get_real("prep_mu_factor");
  k.walls_off_before_compaction = p.get_text("protective_walls_off") == "before_compaction";
  k.grid_grow = p.get_text("grid_embed") == "grow";
  k.grow_time = (p.get_real("grow_time") > 0 ? p.get_real("grow_time") : p.get_real("settle_time")) * sf;
  k.seed = p.get_int("seed");
  return k;
}

namespace {
// V_C / V_S of a template (scale-free): from its fidelity record; a single sphere is its own body.
double clump_volume_ratio(const ClumpTemplate& t) {
  if (t.fidelity.mesh_volume > 0 && t.fidelity.clump_volume > 0)
    return t.fidelity.clump_volume / t.fidelity.mesh_volume;
  return t.spheres.size() == 1 ? 1.0 : NAN;
}
} // namespace

FillResult fill(Setup& st, const ClumpLibrary& lib, const SpecimenKeys& k, const V4& lo, const V4& hi,
                std::uint64_t seed, double radius) {
  if (lib.templates.empty())
    fail(k.library, "the clump library holds no templates");
  const double plan = radius > 0 ? kPi * radius * radius : (hi.x - lo.x) * (hi.y - lo.y);
  const double region = plan * (hi.z - lo.z);
  std::mt19937_64 rng(seed);
  const auto d = draw_diameters(k.grading, (1 - k.porosity0) * region, rng);
  const int mat = st.material_id(k.agg_material, "[protocol] agg_material");
  // Largest first, so that the big ones find room.
  std::vector<size_t> order(d.size());
  for (size_t i = 0; i < d.size(); ++i)
    order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return d[a] > d[b]; });
  // The cell hash holds member spheres: clumps interlock in the initial state, so much denser
  // states than bounding spheres allow can be placed.
  double rmax = 0;
  for (const auto& t : lib.templates)
    for (const auto& q : t.spheres)
      rmax = std::max(rmax, q[3] / equivalent_diameter(t));
  Placer pl(lo, hi, rmax * k.grading.dmax(), seed ^ 0x9e3779b97f4a7c15ull);
  pl.set_cylinder(radius);
  FillResult r;
  const size_t n0 = st.engine.p.size(), c0 = st.engine.clumps.size();
  for (size_t i : order) {
    const ClumpTemplate& t0 = lib.templates[pl.rng()() % lib.templates.size()];
    const ClumpTemplate t = scaled(t0, d[i] / equivalent_diameter(t0));
    const double b = bounding_radius(t);
    std::vector<V4> members;
    for (const auto& q : t.spheres)
      members.push_back({q[0], q[1], q[2], q[3]});
    V4 c;
    std::array<double, 4> q;
    while (!pl.place_group(members, b, c, q, 500))
      pl.raise_top(0.05 * (hi.z - lo.z));
    add_clump(st.engine.p, st.engine.clumps, t, k.solid_density, {c.x, c.y, c.z, 0}, q, mat);
    r.solid_volume += t.volume;
    r.clump_volume += t.volume * clump_volume_ratio(t0);
    r.top = std::max(r.top, c.z + b);
  }
  st.scale_inertia(n0, c0);
  r.clumps = static_cast<long>(d.size());
  r.mass = r.solid_volume * k.solid_density;
  const V4& h = pl.hi();
  r.porosity = 1 - r.solid_volume / (plan * (h.z - lo.z));
  return r;
}

double coordination_number(const Engine& e) {
  // Distinct body pairs in contact: several member contacts between two clumps count once.
  auto body = [&](int i) { return e.p.body[i] >= 0 ? e.p.body[i] : -1 - e.p.id[i]; };
  std::set<std::pair<long, long>> pairs;
  size_t bodies = e.clumps.size();
  for (size_t i = 0; i < e.p.size(); ++i) {
    if (e.p.body[i] < 0 && !(e.p.flags[i] & Particles::kGrid))
      ++bodies;
    if (e.nl.start.empty())
      continue;
    for (int k = e.nl.start[i]; k < e.nl.start[i + 1]; ++k) {
      const int j = e.nl.j[k];
      if (e.nl.fs[k].w == 0 || (e.p.flags[i] & Particles::kGrid) || (e.p.flags[j] & Particles::kGrid))
        continue;
      const V4 dd = e.p.pos[j] - e.p.pos[static_cast<int>(i)];
      if (norm(dd) >= e.p.pos[i].w + e.p.pos[j].w)
        continue;
      long a = body(static_cast<int>(i)), b = body(j);
      if (a > b)
        std::swap(a, b);
      pairs.insert({a, b});
    }
  }
  return bodies ? 2.0 * static_cast<double>(pairs.size()) / static_cast<double>(bodies) : 0;
}

double specimen_top(const Engine& e) {
  double top = -1e300;
  for (size_t i = 0; i < e.p.size(); ++i)
    if (!(e.p.flags[i] & Particles::kGrid))
      top = std::max(top, e.p.pos[i].z + e.p.pos[i].w);
  return top;
}

void report_state(Setup& st, const std::string& prefix, double floor_z, double top_z, double area,
                  double mass, double solid_density, double clump_volume) {
  report_state_volume(st, prefix, top_z - floor_z, area * (top_z - floor_z), mass, solid_density, clump_volume);
}

void report_state_volume(Setup& st, const std::string& prefix, double h, double volume, double mass,
                         double solid_density, double clump_volume) {
  const double rho = mass / volume;
  report_set(st.report, prefix + ".height [m]", h);
  report_set(st.report, prefix + ".dry_density [kg/m3]", rho);
  report_set(st.report, prefix + ".porosity [-]", 1 - rho / solid_density);
  if (std::isfinite(clump_volume))
    report_set(st.report, prefix + ".clump_solid_fraction [-]", clump_volume / volume);
  report_set(st.report, prefix + ".coordination [-]", coordination_number(st.engine));
  report_set(st.report, prefix + ".unbalanced_force_ratio [-]", st.engine.unbalanced_force_ratio());
}

Stage settle(const std::string& name, double max_t, double min_t, double ubf) {
  Stage s;
  s.name = name;
  s.max_duration = max_t;
  s.min_duration = min_t;
  s.done = [ubf](const Setup& st) { return st.engine.unbalanced_force_ratio() < ubf; };
  s.leave = [name](Setup& st) {
    report_set(st.report, name + ".unbalanced_force_ratio [-]", st.engine.unbalanced_force_ratio());
    report_set(st.report, name + ".end_time [s]", st.engine.time);
  };
  return s;
}

double layers_clump_volume(const Report& r) {
  return report_get(r, "lower.clump_volume [m3]") + report_get(r, "upper.clump_volume [m3]");
}

Stage compact(const std::string& name, size_t wall, double floor_z, double area, const std::string& layer,
              const SpecimenKeys& k, double travel) {
  const std::string mass_key = layer + ".mass [kg]";
  Stage s;
  s.name = name;
  s.max_duration = k.deposit_time + k.settle_time;
  s.extend_to = s.max_duration + travel / k.compact_speed;
  auto target_z = [=](const Setup& st) {
    return k.dry_density > 0 ? floor_z + report_get(st.report, mass_key) / (k.dry_density * area) : -kInf;
  };
  auto stress = [=](const Setup& st) {
    const Wall& w = st.engine.walls[wall];
    return -dot(w.force, w.normal) / area;
  };
  s.enter = [=](Setup& st) { // bring the plate down to the specimen's surface at once
    Wall& w = st.engine.walls[wall];
    w.point.z = std::min(w.point.z, specimen_top(st.engine) + 1e-3);
  };
  s.control = [=](Setup& st, double) {
    Wall& w = st.engine.walls[wall];
    const bool go = k.dry_density > 0 && w.point.z > target_z(st) && stress(st) < k.compact_cap;
    w.velocity = {0, 0, go ? -k.compact_speed : 0.0, 0};
  };
  s.extend = [=](const Setup& st) { return st.engine.walls[wall].velocity.z < 0; }; // still moving down
  s.done = [=](const Setup& st) {
    const Wall& w = st.engine.walls[wall];
    // The cap only pauses the plate (a dynamic peak relaxes); the stage ends at the target
    // height in equilibrium, or at its time with what it reached.
    const bool there = k.dry_density <= 0 || w.point.z <= target_z(st) + 1e-4;
    return there && st.engine.unbalanced_force_ratio() < k.ubf;
  };
  s.leave = [=](Setup& st) {
    Wall& w = st.engine.walls[wall];
    w.velocity = {};
    const double top = stress(st) > 0 ? w.point.z : specimen_top(st.engine);
    report_state(st, name, floor_z, top, area, report_get(st.report, mass_key), k.solid_density,
                 report_get(st.report, layer + ".clump_volume [m3]"));
    report_set(st.report, name + ".plate_stress [Pa]", stress(st));
    report_set(st.report, name + ".target_reached [-]", top <= target_z(st) + 1e-3 ? 1 : 0);
  };
  return s;
}

void set_friction(Setup& st, int material, double mu, double mu_r) {
  auto p = st.engine.table.get(material, material);
  p.mu = mu;
  p.mu_r = mu_r;
  st.engine.table.set(material, material, p);
}

} // namespace interlock::solver::prep
