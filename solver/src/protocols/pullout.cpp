// Pullout (seeds 000, 002, 003): a rigid box L x W x H with a slot in the front wall at the grid
// level; the lower half filled, deposited and compacted to the target density under a lid; the
// grid inserted between two frictionless protective walls; the upper half filled, deposited and
// compacted by the top plate; the protective walls removed and the specimen settled; the normal
// stress applied by the servo-controlled top plate; the clamp outside the box pulled at a rate
// ramped from zero over the first millimetres, then constant.
#include "interlock/solver/protocols/grid_place.hpp"
#include "interlock/solver/protocols/layered.hpp"
#include "interlock/solver/protocols/protocol.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <memory>

namespace interlock::solver {
namespace {
using prep::plane_wall;

// A rectangle in the plane x = x0 facing +x, spanning y in [-hw, hw] and z in [z0, z1].
Wall front_rect(const std::string& name, double x0, double hw, double z0, double z1, int material) {
  return prep::rect_wall(name, {x0, 0, 0.5 * (z0 + z1), 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, hw, 0.5 * (z1 - z0), material);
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
  prep::declare_normal_load(p, "25", "normal stress on the top plate (seed 000: 12.5, 25, 50 kPa)");
  p.real("pull_rate", "5", Dim::Velocity, "mm/s", 0, kInf, true,
         "clamp speed after the ramp (seed 003: 5 mm/s; seed 000: 1 mm/min in the laboratory)");
  p.real("ramp", "1.5", Dim::Length, "mm", 0, kInf, false, "the rate rises linearly from zero over this clamp displacement (seed 002: 1-2 mm)");
  p.real("pull_distance", "45", Dim::Length, "mm", 0, kInf, true, "clamp displacement at the end (seed 000: 45 mm)");
  p.choice("clamp", "slack", {"slack", "held"},
           "slack: until the pull the clamp follows the grid along x, carrying no force (a geogrid "
           "cannot push on its clamp: it buckles outside the box), and the pull starts from a "
           "grid free of the preparation's compression; held: fixed from the grid's insertion");
  p.real("pull_mass_scaling", "0", Dim::None, "", 0, kInf, false,
         "the grid material's mass scaling during the pull (0: keep the scene's); a heavy grid "
         "speeds up the preparation, a light one keeps the pull free of its inertia (with grid_release = "
         "pull it may differ in a run from a state saved after the normal load)");
  p.choice("grid_release", "pull", {"pull", "load"},
           "when the grid takes pull_mass_scaling: at the pull, or at the normal load, so that the "
           "specimen settles under its load around the grid as it will be pulled (a heavy grid "
           "holds the ballast above it up for as long as it stays heavy)");
}

void build_pullout(Setup& st, const Scene& sc) {
  const ParamSet& p = sc.protocol_params;
  const std::string where = sc.path + " [protocol]";
  const prep::SpecimenKeys k = prep::read_specimen_keys(st, sc);
  if (k.grid_grow)
    fail(where, "grid_embed", "grow", "not in a pullout box: the grid passes the front wall's slot from the start");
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
  const double tall = 3 * H, A = L * W;
  auto& walls = st.engine.walls;
  walls.push_back(plane_wall("floor", {0, 0, 0, 0}, {0, 0, 1, 0}, wm));
  walls.push_back(plane_wall("back", {L, 0, 0, 0}, {-1, 0, 0, 0}, wm));
  walls.push_back(plane_wall("left", {0, -W / 2, 0, 0}, {0, 1, 0, 0}, wm));
  walls.push_back(plane_wall("right", {0, W / 2, 0, 0}, {0, -1, 0, 0}, wm));
  walls.push_back(front_rect("front_lower", 0, W / 2, 0, zg - slot / 2, wm));
  walls.push_back(front_rect("front_upper", 0, W / 2, zg + slot / 2, tall, wm));
  const size_t cover = walls.size();
  walls.push_back(front_rect("slot_cover", 0, W / 2, zg - slot / 2, zg + slot / 2, wm));
  const size_t lid = walls.size();
  walls.push_back(plane_wall("lid", {0, 0, tall, 0}, {0, 0, -1, 0}, pm));
  const size_t gfloor = walls.size();
  walls.push_back(plane_wall("grid_floor", {0, 0, zg - hp, 0}, {0, 0, 1, 0}, pm));
  const size_t prot = walls.size();
  walls.push_back(plane_wall("protective_upper", {0, 0, zg + hp, 0}, {0, 0, 1, 0}, pm));
  const size_t top = walls.size();
  walls.push_back(plane_wall("top", {0, 0, tall, 0}, {0, 0, -1, 0}, wm));
  walls[gfloor].active = walls[prot].active = walls[top].active = false;

  prep::Layered lay;
  lay.lower_lo = lay.upper_lo = {0, -W / 2, 0, 0};
  lay.lower_hi = lay.upper_hi = {L, W / 2, 0, 0};
  lay.level = zg;
  lay.gap = hp;
  lay.top = H;
  lay.lid = lid;
  lay.top_plate = top;
  lay.grid = static_cast<long>(g);
  lay.grid_offset = offset;
  lay.on_insert_off = {cover};
  lay.on_insert_on = {gfloor, prot};
  lay.removed = {lid, gfloor, prot};
  prep::add_layered_stages(st, lay, k, std::make_shared<const ClumpLibrary>(read_clumps(k.library)), where);

  prep::NormalLoad nl = prep::read_normal_load(p);
  nl.plate = top;
  nl.area = A;
  nl.volume = [A](double z) { return A * z; };
  st.stages.push_back(prep::normal_load(nl, k));
  const double pull_ms = p.get_real("pull_mass_scaling");
  const int gm = st.material_id(gr.material, where);
  // The grid takes its pull mass once (a stage's enter runs once, also across a resume).
  auto release = [=](Setup& s, const char* stage) {
    if (pull_ms > 0) {
      s.rescale_material(gm, pull_ms, stage);
    }
  };
  const bool at_load = p.get_text("grid_release") == "load";
  if (at_load) {
    auto& load = st.stages.back();
    auto inner = load.enter;
    load.enter = [=](Setup& s) {
      release(s, "normal.load");
      if (inner)
        inner(s);
    };
  }

  if (p.get_text("clamp") == "slack")
    for (auto& stage : st.stages) { // the preparation and the normal load
      // x_clamp' = c F_x with c K dt = 1 (K: the bonds holding the clamp, (k_n + k_s) A each,
      // an upper bound of the grid's stiffness behind it): the clamp moves at most as far as
      // frees it in one step, never past.
      // K is recomputed when bonds are added or break (a softening bond only lowers the true
      // stiffness, so the cached one stays an upper bound).
      auto inner = stage.control;
      auto cache = std::make_shared<std::array<double, 3>>(std::array<double, 3>{-1, -1, 0});
      stage.control = [=](Setup& s, double t) {
        if (inner)
          inner(s, t);
        if (s.grids[g].first_id < 0)
          return;
        auto& [nb, broken, K] = *cache;
        if (nb != static_cast<double>(s.engine.bond_count()) || broken != s.engine.bonds_broken) {
          nb = static_cast<double>(s.engine.bond_count());
          broken = s.engine.bonds_broken;
          K = clamp_stiffness(s, g, clamp);
        }
        const double vx = K > 0 ? clamp_force(s, g, clamp).x / (K * s.engine.dt) : 0.0;
        set_clamp_velocity(s, g, clamp, {vx, 0, 0, 0});
      };
    }

  const double v = p.get_real("pull_rate"), ramp = p.get_real("ramp"), dist = p.get_real("pull_distance");
  const double t_ramp = ramp > 0 ? 2 * ramp / v : 0;
  auto clamp_f = [=](const Setup& s) { return clamp_force(s, g, clamp).x; }; // the resistance, +x
  // Clamp displacement from where the pull starts.
  auto clamp_disp = [=](const Setup& s) {
    return -clamp_displacement(s, g, clamp).x + report_get(s.report, "pull.clamp_x0 [m]", 0.0);
  };
  Stage s7;
  s7.name = "pull";
  s7.enter = [=](Setup& s) {
    set_clamp_velocity(s, g, clamp, {});
    report_set(s.report, "pull.clamp_x0 [m]", clamp_displacement(s, g, clamp).x);
    report_set(s.report, "pull.initial_force [N]", clamp_f(s));
    if (!at_load)
      release(s, "pull");
  };
  s7.max_duration = t_ramp + (dist - std::min(ramp, dist)) / v;
  s7.control = [=](Setup& s, double t) {
    set_clamp_velocity(s, g, clamp, {-ramp_speed(v, t_ramp, t + s.engine.dt), 0, 0, 0});
    const double f = clamp_f(s);
    if (f > report_get(s.report, "pullout.peak_force [N]", -kInf)) {
      report_set(s.report, "pullout.peak_force [N]", f);
      report_set(s.report, "pullout.peak_force_per_m [N/m]", f / gw);
      report_set(s.report, "pullout.displacement_at_peak [m]", clamp_disp(s));
    }
  };
  s7.leave = [=](Setup& s) {
    set_clamp_velocity(s, g, clamp, {});
    report_set(s.report, "pull.rate [m/s]", v);
  };
  st.stages.push_back(s7);

  st.extra_series = {"pullout.displacement [m]", "pullout.force [N]", "pullout.force_per_m [N/m]",
                     "plate.settlement [m]", "plate.stress [Pa]"};
  st.extra_row = [=](const Setup& s, std::vector<double>& r) {
    const bool in = s.grids[g].first_id >= 0;
    const double f = in ? clamp_f(s) : 0;
    const double z0 = report_get(s.report, "pull.plate_z0 [m]");
    const Wall& w = s.engine.walls[top];
    r.insert(r.end(), {in ? clamp_disp(s) : 0.0, f, f / gw, std::isfinite(z0) ? z0 - w.point.z : 0.0,
                       w.active ? prep::plate_stress(s, top, A) : 0.0});
  };
}

} // namespace interlock::solver
