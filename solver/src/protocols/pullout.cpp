// Pullout (seeds 000, 002, 003): a rigid box L x W x H with a slot in the front wall at the grid
// level; the lower half filled, deposited and compacted to the target density under a lid; the
// grid inserted between two frictionless protective walls; the upper half filled, deposited and
// compacted by the top plate; the protective walls removed and the specimen settled; the normal
// stress applied by the servo-controlled top plate; the clamp outside the box pulled at a rate
// ramped from zero over the first millimetres, then constant.
#include "interlock/solver/protocols/grid_place.hpp"
#include "interlock/solver/protocols/prep.hpp"
#include "interlock/solver/protocols/protocol.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <memory>

namespace interlock::solver {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

Wall plane(const std::string& name, const V4& point, const V4& normal, int material) {
  Wall w;
  w.name = name;
  w.point = point;
  w.normal = normal;
  w.material = material;
  return w;
}

// A rectangle in the plane x = x0 facing +x, spanning y in [-hw, hw] and z in [z0, z1].
Wall front_rect(const std::string& name, double x0, double hw, double z0, double z1, int material) {
  Wall w = plane(name, {x0, 0, 0.5 * (z0 + z1), 0}, {1, 0, 0, 0}, material);
  w.u = {0, 1, 0, 0};
  w.v = cross(w.normal, w.u);
  w.half_u = hw;
  w.half_v = 0.5 * (z1 - z0);
  return w;
}

} // namespace

void declare_pullout(ParamSet& p) {
  prep::declare_specimen(p);
  p.text("grid", "", "the [grid.NAME] to pull (empty: the scene's only grid); MD along x");
  p.text("protective_material", "wall", "material of the two protective walls around the grid (frictionless in seed 002)");
  p.real("length", "300", Dim::Length, "mm", 0, kInf, true, "box length along the pull (seed 000: 300 mm)");
  p.real("width", "300", Dim::Length, "mm", 0, kInf, true, "box width (seed 000: 300 mm)");
  p.real("height", "400", Dim::Length, "mm", 0, kInf, true, "box height (seed 000: 400 mm)");
  p.real("grid_level", "0.5", Dim::None, "", 0.1, 0.9, false, "grid height as a fraction of the box height");
  p.real("slot", "10", Dim::Length, "mm", 0, kInf, true, "front slot height (seed 000: 10 mm)");
  p.real("protective_gap", "1", Dim::Length, "mm", 0, kInf, false,
         "clearance between the grid's surfaces and the protective walls");
  p.real("embed", "15", Dim::Length, "mm", 0, kInf, false,
         "distance of the grid's first junction column behind the front wall");
  p.real("normal_stress", "25", Dim::Stress, "kPa", 0, kInf, true, "normal stress on the top plate (seed 000: 12.5, 25, 50 kPa)");
  p.real("servo_gain", "2e-6", Dim::None, "", 0, kInf, true, "top plate servo gain, m/s per Pa");
  p.real("servo_max_speed", "0.05", Dim::None, "", 0, kInf, true, "top plate servo speed limit, m/s");
  p.real("stress_tolerance", "0.03", Dim::None, "", 0, 1, true,
         "the loading stage ends when the plate stress is within this fraction of the target");
  p.real("pull_rate", "5", Dim::Length, "mm", 0, kInf, true,
         "clamp speed after the ramp, mm/s (seed 003: 5 mm/s; seed 000: 1 mm/min in the laboratory)");
  p.real("ramp", "1.5", Dim::Length, "mm", 0, kInf, false, "the rate rises linearly from zero over this clamp displacement (seed 002: 1-2 mm)");
  p.real("pull_distance", "45", Dim::Length, "mm", 0, kInf, true, "clamp displacement at the end (seed 000: 45 mm)");
  p.real("pull_mass_scaling", "0", Dim::None, "", 0, kInf, false,
         "the grid material's mass scaling during the pull (0: keep the scene's); a heavy grid "
         "speeds up the preparation, a light one keeps the pull free of its inertia");
}

void build_pullout(Setup& st, const Scene& sc) {
  const ParamSet& p = sc.protocol_params;
  const std::string where = sc.path + " [protocol]";
  const prep::SpecimenKeys k = prep::read_specimen_keys(st, sc);
  const double L = p.get_real("length"), W = p.get_real("width"), H = p.get_real("height");
  const double zg = p.get_real("grid_level") * H, slot = p.get_real("slot");
  const size_t g = grid_index(st, p.get_text("grid"), where);
  GridRecord& gr = st.grids[g];
  const GridBox box = grid_box(gr.spec);
  const double hp = 0.5 * (box.hi[2] - box.lo[2]) + p.get_real("protective_gap");
  if (slot < 2 * (hp - p.get_real("protective_gap")))
    fail(where, "slot", p.value_text("slot"), fmt::format("narrower than the grid ({:.1f} mm thick)", 2e3 * (hp - p.get_real("protective_gap"))));
  const V4 offset{p.get_real("embed"), -0.5 * (box.lo[1] + box.hi[1]), zg - 0.5 * (box.lo[2] + box.hi[2]), 0};
  if (box.hi[0] + offset.x > L - k.grading.dmax())
    fail(where, "length", p.value_text("length"),
         fmt::format("the grid reaches x = {:.0f} mm: too long for the box", 1e3 * (box.hi[0] + offset.x)));
  if (box.hi[1] - box.lo[1] > W)
    fail(where, "width", p.value_text("width"), "narrower than the grid");
  // The clamp is what sticks out of the box.
  const auto clamp = set_clamp(gr.spec, [&](const Vec3& x) { return x[0] + offset.x < 0; });
  if (clamp.empty())
    fail(where, "embed", p.value_text("embed"),
         "no part of the grid reaches out of the box: generate it with gridgen --clamp-length > embed");
  const double gw = box.hi[1] - box.lo[1];

  const int wm = st.material_id(k.wall_material, where), pm = st.material_id(p.get_text("protective_material"), where);
  const int am = st.material_id(k.agg_material, where);
  const double tall = 3 * H, A = L * W;
  auto& walls = st.engine.walls;
  walls.push_back(plane("floor", {0, 0, 0, 0}, {0, 0, 1, 0}, wm));
  walls.push_back(plane("back", {L, 0, 0, 0}, {-1, 0, 0, 0}, wm));
  walls.push_back(plane("left", {0, -W / 2, 0, 0}, {0, 1, 0, 0}, wm));
  walls.push_back(plane("right", {0, W / 2, 0, 0}, {0, -1, 0, 0}, wm));
  walls.push_back(front_rect("front_lower", 0, W / 2, 0, zg - slot / 2, wm));
  walls.push_back(front_rect("front_upper", 0, W / 2, zg + slot / 2, tall, wm));
  const size_t cover = walls.size();
  walls.push_back(front_rect("slot_cover", 0, W / 2, zg - slot / 2, zg + slot / 2, wm));
  const size_t lid = walls.size();
  walls.push_back(plane("lid", {0, 0, tall, 0}, {0, 0, -1, 0}, pm));
  const size_t gfloor = walls.size();
  walls.push_back(plane("grid_floor", {0, 0, zg - hp, 0}, {0, 0, 1, 0}, pm));
  const size_t prot = walls.size();
  walls.push_back(plane("protective_upper", {0, 0, zg + hp, 0}, {0, 0, 1, 0}, pm));
  const size_t top = walls.size();
  walls.push_back(plane("top", {0, 0, tall, 0}, {0, 0, -1, 0}, wm));
  walls[gfloor].active = walls[prot].active = walls[top].active = false;

  const ClumpLibrary lib = read_clumps(k.library);
  auto lib_ptr = std::make_shared<const ClumpLibrary>(lib);
  const double mu = st.engine.table.get(am, am).mu;
  const double rho_d = k.dry_density > 0 ? k.dry_density : 0.6 * k.solid_density;
  auto fill_part = [=](Setup& s, const std::string& name, double z0, double z1, std::uint64_t seed, size_t lid_wall) {
    const double solid = rho_d * A * (z1 - z0) / k.solid_density;
    const double zr = z0 + solid / ((1 - k.porosity0) * A);
    const auto r = prep::fill(s, *lib_ptr, k, {0, -W / 2, z0, 0}, {L, W / 2, zr, 0}, seed);
    report_set(s.report, name + ".mass [kg]", r.mass);
    report_set(s.report, name + ".clumps [-]", static_cast<double>(r.clumps));
    report_set(s.report, name + ".initial_porosity [-]", r.porosity);
    Wall& w = s.engine.walls[lid_wall];
    w.active = true;
    w.point.z = r.top + 1e-3;
    prep::set_friction(s, am, mu * k.prep_mu_factor);
    s.retime(name);
  };

  Stage s1 = prep::settle("lower.deposit", k.deposit_time, 0.05, k.ubf);
  s1.enter = [=](Setup& s) { fill_part(s, "lower", 0, zg - hp, static_cast<std::uint64_t>(k.seed), lid); };
  st.stages.push_back(s1);
  st.stages.push_back(prep::compact("lower.compact", lid, 0, A, "lower.mass [kg]", k));

  Stage s3 = prep::settle("upper.deposit", k.deposit_time, 0.05, k.ubf);
  s3.enter = [=](Setup& s) {
    Wall& l = s.engine.walls[lid];
    l.velocity = {};
    report_set(s.report, "lower.lid_z [m]", l.point.z);
    if (l.point.z > zg - hp + 1e-3)
      fail(where, "dry_density", fmt::format("{:g}", k.dry_density),
           fmt::format("the lower half could not be compacted to the grid level (the lid stopped at "
                       "z = {:.1f} mm, above {:.1f} mm, reaching {:.0f} kg/m3): raise compact_cap or "
                       "deposit_time, or lower dry_density",
                       1e3 * l.point.z, 1e3 * (zg - hp), report_get(s.report, "lower.compact.dry_density [kg/m3]")));
    s.engine.walls[cover].active = false;
    s.engine.walls[gfloor].active = s.engine.walls[prot].active = true;
    s.insert_grid(g, offset);
    fill_part(s, "upper", zg + hp, H, static_cast<std::uint64_t>(k.seed) + 7919, top);
  };
  st.stages.push_back(s3);
  st.stages.push_back(prep::compact("upper.compact", top, zg + hp, A, "upper.mass [kg]", k));

  Stage s5 = prep::settle("walls.removed", k.settle_time, 0.05, k.ubf);
  s5.enter = [=](Setup& s) {
    for (size_t w : {lid, gfloor, prot})
      s.engine.walls[w].active = false;
    prep::set_friction(s, am, mu);
    s.retime("walls.removed");
  };
  st.stages.push_back(s5);

  const double sn = p.get_real("normal_stress"), tol = p.get_real("stress_tolerance");
  const double gain = p.get_real("servo_gain"), vmax = p.get_real("servo_max_speed");
  Stage s6;
  s6.name = "normal.load";
  s6.max_duration = k.settle_time + k.deposit_time;
  s6.min_duration = 0.02;
  s6.enter = [=](Setup& s) {
    Wall& w = s.engine.walls[top];
    w.servo = true;
    w.servo_target = sn;
    w.servo_area = A;
    w.servo_gain = gain;
    w.servo_max_speed = vmax;
  };
  auto plate_stress = [=](const Setup& s) {
    const Wall& w = s.engine.walls[top];
    return -dot(w.force, w.normal) / A;
  };
  s6.done = [=](const Setup& s) {
    return std::abs(plate_stress(s) - sn) < tol * sn && s.engine.unbalanced_force_ratio() < k.ubf;
  };
  s6.leave = [=](Setup& s) {
    const double m = report_get(s.report, "lower.mass [kg]") + report_get(s.report, "upper.mass [kg]");
    prep::report_state(s, "specimen", 0, s.engine.walls[top].point.z, A, m, k.solid_density);
    report_set(s.report, "specimen.plate_stress [Pa]", plate_stress(s));
    report_set(s.report, "pull.plate_z0 [m]", s.engine.walls[top].point.z);
  };
  st.stages.push_back(s6);

  const double v = p.get_real("pull_rate"), ramp = p.get_real("ramp"), dist = p.get_real("pull_distance");
  const double t_ramp = ramp > 0 ? 2 * ramp / v : 0;
  auto clamp_force = [=](const Setup& s) { // pullout resistance: the grid's pull on the clamp, +x
    double f = 0;
    for (int c : clamp)
      f += s.engine.p.force[s.engine.p.index_of[s.grids[g].first_id + c]].x;
    return f;
  };
  auto clamp_disp = [=](const Setup& s) {
    double d = 0;
    for (int c : clamp)
      d += s.grids[g].spec.spheres.pos[c][0] + s.grids[g].offset.x - s.engine.p.pos[s.engine.p.index_of[s.grids[g].first_id + c]].x;
    return d / static_cast<double>(clamp.size());
  };
  const double pull_ms = p.get_real("pull_mass_scaling");
  const int gm = st.material_id(gr.material, where);
  Stage s7;
  s7.name = "pull";
  s7.enter = [=](Setup& s) {
    if (pull_ms > 0) {
      s.set_mass_scaling(gm, pull_ms);
      s.retime("pull");
    }
  };
  s7.max_duration = t_ramp + (dist - std::min(ramp, dist)) / v;
  s7.control = [=](Setup& s, double t) {
    const double vx = -v * (t_ramp > 0 ? std::min(1.0, (t + s.engine.dt) / t_ramp) : 1.0);
    for (int c : clamp) {
      V4& u = s.engine.p.vel[s.engine.p.index_of[s.grids[g].first_id + c]];
      u = {vx, 0, 0, u.w};
    }
    const double f = clamp_force(s);
    if (f > report_get(s.report, "pullout.peak_force [N]", -kInf)) {
      report_set(s.report, "pullout.peak_force [N]", f);
      report_set(s.report, "pullout.peak_force_per_m [N/m]", f / gw);
      report_set(s.report, "pullout.displacement_at_peak [m]", clamp_disp(s));
    }
  };
  s7.leave = [=](Setup& s) {
    for (int c : clamp) {
      V4& u = s.engine.p.vel[s.engine.p.index_of[s.grids[g].first_id + c]];
      u = {0, 0, 0, u.w};
    }
    report_set(s.report, "pull.rate [m/s]", v);
  };
  st.stages.push_back(s7);

  st.extra_series = {"pullout.displacement [m]", "pullout.force [N]", "pullout.force_per_m [N/m]",
                     "plate.settlement [m]", "plate.stress [Pa]"};
  st.extra_row = [=](const Setup& s, std::vector<double>& r) {
    const bool in = s.grids[g].first_id >= 0;
    const double f = in ? clamp_force(s) : 0;
    const double z0 = report_get(s.report, "pull.plate_z0 [m]");
    const Wall& w = s.engine.walls[top];
    r.insert(r.end(), {in ? clamp_disp(s) : 0.0, f, f / gw, std::isfinite(z0) ? z0 - w.point.z : 0.0,
                       w.active ? plate_stress(s) : 0.0});
  };
}

} // namespace interlock::solver
