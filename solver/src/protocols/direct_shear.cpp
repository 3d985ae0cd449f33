// Direct shear of aggregate alone or of a grid-aggregate interface (seed 001): an upper box
// Lu x W x Hu fixed over a longer lower box Ll x W x Hl, rigid frictionless walls; the lower
// box filled and compacted to the shear plane, the grid (if any) laid on it between two
// protective walls with its leading end clamped to the lower box, the upper box filled and
// compacted; a servo top plate applies the normal stress; the lower box moves along +x at a
// rate ramped from zero then constant. The lower box's overhang on either side of the upper box
// is covered by the upper box's flanges at the shear plane, so the sheared area stays Lu x W.
#include "interlock/solver/protocols/grid_place.hpp"
#include "interlock/solver/protocols/layered.hpp"
#include "interlock/solver/protocols/protocol.hpp"

#include "interlock/core/error.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace interlock::solver {
namespace {

// A wall x = x0 facing `nx` (+1 or -1) across the box width, from z0 to z1.
Wall end_wall(const std::string& name, double x0, double nx, double hw, double z0, double z1, int m) {
  return prep::rect_wall(name, {x0, 0, 0.5 * (z0 + z1), 0}, {nx, 0, 0, 0}, {0, 1, 0, 0}, hw, 0.5 * (z1 - z0), m);
}
// A horizontal sheet z = z0 over x in [x0, x1] across the box width.
Wall flange(const std::string& name, double x0, double x1, double z0, double hw, int m) {
  return prep::rect_wall(name, {0.5 * (x0 + x1), 0, z0, 0}, {0, 0, -1, 0}, {1, 0, 0, 0}, 0.5 * (x1 - x0), hw, m);
}
} // namespace

void declare_direct_shear(ParamSet& p) {
  prep::declare_specimen(p);
  p.text("grid", "", "the [grid.NAME] at the shear plane, MD along the shear (empty: the scene's only "
                     "grid; \"none\" or no grid section: the aggregate alone)");
  p.text("protective_material", "wall", "material of the two protective walls around the grid");
  p.real("upper_length", "300", Dim::Length, "mm", 0, kInf, true, "upper box length along the shear (seed 001: 300 mm)");
  p.real("lower_length", "360", Dim::Length, "mm", 0, kInf, true, "lower box length (seed 001: 360 mm)");
  p.real("width", "300", Dim::Length, "mm", 0, kInf, true, "box width (seed 001: 300 mm)");
  p.real("upper_height", "200", Dim::Length, "mm", 0, kInf, true, "upper box height (seed 001: 200 mm)");
  p.real("lower_height", "200", Dim::Length, "mm", 0, kInf, true, "lower box height (seed 001: 200 mm)");
  p.real("protective_gap", "1", Dim::Length, "mm", 0, kInf, false,
         "clearance between the grid's surfaces and the protective walls");
  p.real("end_gap", "2", Dim::Length, "mm", 0, kInf, false,
         "clearance between the grid's leading end and the lower box's leading wall");
  prep::declare_normal_load(p, "50", "normal stress on the top plate (seed 001: 50, 100, 150, 200 kPa)");
  p.real("shear_rate", "2", Dim::Velocity, "mm/s", 0, kInf, true,
         "lower box speed after the ramp (seed 001: 1 mm/min in the laboratory)");
  p.real("ramp", "1", Dim::Length, "mm", 0, kInf, false, "the rate rises linearly from zero over this displacement");
  p.real("shear_distance", "30", Dim::Length, "mm", 0, kInf, true,
         "lower box displacement at the end (seed 001: 30 mm); at most (lower - upper length) / 2");
  p.real("shear_frames", "0", Dim::Length, "mm", 0, kInf, false,
         "a frame every this much shear displacement at the constant rate (0: the run's frame_interval): "
         "what postproc's shear-band, resistance and roses read over the shear");
  p.real("peak_window", "1", Dim::Length, "mm", 0, kInf, false,
         "the peak is taken on the shear force averaged (exponentially) over this displacement; the "
         "displacement at the peak is corrected for the average's lag");
}

void build_direct_shear(Setup& st, const Scene& sc) {
  const ParamSet& p = sc.protocol_params;
  const std::string where = sc.path + " [protocol]";
  const prep::SpecimenKeys k = prep::read_specimen_keys(st, sc);
  const double Lu = p.get_real("upper_length"), Ll = p.get_real("lower_length"), W = p.get_real("width");
  const double Hu = p.get_real("upper_height"), Hl = p.get_real("lower_height");
  const double dist = p.get_real("shear_distance");
  if (Ll < Lu)
    fail(where, "lower_length", p.value_text("lower_length"), "shorter than the upper box");
  const double xu0 = 0.5 * (Ll - Lu), xu1 = xu0 + Lu, over = Ll - Lu;
  if (dist > xu0 + 1e-12)
    fail(where, "shear_distance", p.value_text("shear_distance"),
         fmt::format("beyond the lower box's overhang ({:.1f} mm): the sheared area would shrink", 1e3 * xu0));
  const std::string gname = p.get_text("grid");
  const bool reinforced = gname != "none" && !st.grids.empty();

  long g = -1;
  double hp = 0;
  V4 offset;
  std::vector<int> clamp;
  if (reinforced) {
    g = static_cast<long>(grid_index(st, gname, where));
    GridRecord& gr = st.grids[static_cast<size_t>(g)];
    const GridBox box = grid_box(gr.spec);
    hp = 0.5 * (box.hi[2] - box.lo[2]) + p.get_real("protective_gap");
    offset = {Ll - p.get_real("end_gap") - box.hi[0], -0.5 * (box.lo[1] + box.hi[1]), Hl - 0.5 * (box.lo[2] + box.hi[2]), 0};
    if (box.lo[0] + offset.x < 0)
      fail(where, "lower_length", p.value_text("lower_length"),
           fmt::format("shorter than the grid ({:.0f} mm)", 1e3 * (box.hi[0] - box.lo[0])));
    if (box.hi[1] - box.lo[1] > W)
      fail(where, "width", p.value_text("width"), "narrower than the grid");
    if (hp > 0.5 * Hl || hp > 0.5 * Hu)
      fail(where, "lower_height", p.value_text("lower_height"), "too low for the grid");
    // The clamp: the grid's leading end, beyond the upper box (under the flange), fixed to the lower box.
    clamp = set_clamp(gr.spec, [&](const Vec3& x) { return x[0] + offset.x > xu1; });
    if (clamp.empty())
      fail(where, "lower_length", p.value_text("lower_length"),
           "the grid does not reach beyond the upper box: nothing to clamp to the lower box");
  }

  // The upper box (and its flanges) stands on the grid's protective gap: the grid passes between
  // the boxes as in the laboratory.
  const double zb = Hl + hp;
  const int wm = st.material_id(k.wall_material, where), pm = st.material_id(p.get_text("protective_material"), where);
  const double tall = 3 * (Hl + Hu), hw = W / 2;
  auto& walls = st.engine.walls;
  const size_t lower0 = walls.size(); // floor, lower ends: they move with the lower box
  walls.push_back(prep::plane_wall("lower.floor", {0, 0, 0, 0}, {0, 0, 1, 0}, wm));
  walls.push_back(end_wall("lower.back", 0, 1, hw, 0, Hl, wm));
  walls.push_back(end_wall("lower.front", Ll, -1, hw, 0, Hl, wm));
  const size_t lower1 = walls.size();
  walls.push_back(prep::plane_wall("side.left", {0, -hw, 0, 0}, {0, 1, 0, 0}, wm));
  walls.push_back(prep::plane_wall("side.right", {0, hw, 0, 0}, {0, -1, 0, 0}, wm));
  const size_t prep0 = walls.size(); // the lower layer's deposit: ends as high as the fill
  walls.push_back(end_wall("prep.back", 0, 1, hw, 0, tall, wm));
  walls.push_back(end_wall("prep.front", Ll, -1, hw, 0, tall, wm));
  const size_t upper0 = walls.size(); // the upper box and its flanges: in from the upper layer on
  walls.push_back(end_wall("upper.back", xu0, 1, hw, zb, tall, wm));
  walls.push_back(end_wall("upper.front", xu1, -1, hw, zb, tall, wm));
  walls.push_back(flange("upper.flange_back", xu0 - over - 0.05, xu0, zb, hw, wm));
  walls.push_back(flange("upper.flange_front", xu1, xu1 + over + 0.05, zb, hw, wm));
  const size_t lid = walls.size();
  walls.push_back(prep::plane_wall("lid", {0, 0, tall, 0}, {0, 0, -1, 0}, pm));
  const double hw_prep = prep::protective_half_gap(k, hp);
  const size_t gfloor = walls.size();
  walls.push_back(prep::plane_wall("grid_floor", {0, 0, Hl - hw_prep, 0}, {0, 0, 1, 0}, pm));
  const size_t prot = walls.size();
  walls.push_back(prep::plane_wall("protective_upper", {0, 0, Hl + hw_prep, 0}, {0, 0, 1, 0}, pm));
  const size_t top = walls.size();
  walls.push_back(prep::plane_wall("top", {0, 0, tall, 0}, {0, 0, -1, 0}, wm));
  for (size_t w = upper0; w < walls.size(); ++w)
    if (w != lid)
      walls[w].active = false;

  prep::Layered lay;
  lay.lower_lo = {0, -hw, 0, 0};
  lay.lower_hi = {Ll, hw, 0, 0};
  lay.upper_lo = {xu0, -hw, 0, 0};
  lay.upper_hi = {xu1, hw, 0, 0};
  lay.level = Hl;
  lay.gap = hw_prep;
  lay.top = Hl + Hu;
  lay.lid = lid;
  lay.top_plate = top;
  lay.grid = g;
  lay.grid_offset = offset;
  lay.on_insert_off = {prep0, prep0 + 1};
  // The protective walls also divide the layers without a grid: the lid holds the lower layer
  // down but lets the upper one through from above.
  lay.on_insert_on = {upper0, upper0 + 1, upper0 + 2, upper0 + 3, gfloor, prot};
  lay.removed = {lid, gfloor, prot};
  prep::add_layered_stages(st, lay, k, std::make_shared<const ClumpLibrary>(read_clumps(k.library)), where);

  const double A = Lu * W;
  prep::NormalLoad nl = prep::read_normal_load(p);
  nl.plate = top;
  nl.area = A;
  nl.volume = [=](double z) { return Ll * W * Hl + A * (z - Hl); };
  const Stage load = prep::normal_load(nl, k);
  if (reinforced && k.grid_grow)
    st.stages.push_back(prep::grid_grow(lay, k, load.enter));
  st.stages.push_back(load);

  const double v = p.get_real("shear_rate"), ramp = p.get_real("ramp");
  const double t_ramp = ramp > 0 ? 2 * ramp / v : 0, t_avg = p.get_real("peak_window") / v;
  // The shear force: what the upper specimen exerts on the upper box's ends (the force that holds it).
  auto shear_force = [=](const Setup& s) { return s.engine.walls[upper0].force.x + s.engine.walls[upper0 + 1].force.x; };
  auto shear_disp = [=](const Setup& s) { return s.engine.walls[lower0].point.x; };
  Stage sh;
  sh.name = "shear";
  sh.max_duration = t_ramp + (dist - std::min(ramp, dist)) / v;
  sh.frame_interval = p.get_real("shear_frames") / v;
  sh.enter = [=](Setup& s) { report_set(s.report, "shear.smoothed_force [N]", 0); };
  sh.control = [=](Setup& s, double t) {
    const V4 u{ramp_speed(v, t_ramp, t + s.engine.dt), 0, 0, 0};
    for (size_t w = lower0; w < lower1; ++w)
      s.engine.walls[w].velocity = u;
    if (g >= 0)
      set_clamp_velocity(s, static_cast<size_t>(g), clamp, u);
    // Exponential average of the force over `peak_window` of displacement, and its peak.
    const double a = t_avg > 0 ? std::min(1.0, s.engine.dt / t_avg) : 1.0;
    const double fa = report_get(s.report, "shear.smoothed_force [N]") * (1 - a) + a * shear_force(s);
    report_set(s.report, "shear.smoothed_force [N]", fa);
    if (t > t_ramp && fa > report_get(s.report, "shear.peak_force [N]", -kInf)) {
      report_set(s.report, "shear.peak_force [N]", fa);
      report_set(s.report, "shear.peak_stress [Pa]", fa / A);
      report_set(s.report, "shear.peak_stress_ratio [-]", fa / A / nl.stress);
      report_set(s.report, "shear.displacement_at_peak [m]", shear_disp(s) - v * t_avg);
    }
  };
  sh.leave = [=](Setup& s) {
    for (size_t w = lower0; w < lower1; ++w)
      s.engine.walls[w].velocity = {};
    if (g >= 0)
      set_clamp_velocity(s, static_cast<size_t>(g), clamp, {});
    report_set(s.report, "shear.rate [m/s]", v);
    report_set(s.report, "shear.reinforced [-]", g >= 0 ? 1 : 0);
    report_set(s.report, "shear.normal_stress [Pa]", nl.stress);
  };
  st.stages.push_back(sh);

  st.extra_series = {"shear.displacement [m]", "shear.force [N]", "shear.stress [Pa]", "shear.vertical [m]",
                     "plate.stress [Pa]", "grid.clamp_force [N]"}; // the grid's tension at the clamp
  st.extra_row = [=](const Setup& s, std::vector<double>& r) {
    const double f = shear_force(s), z0 = report_get(s.report, "pull.plate_z0 [m]");
    const Wall& w = s.engine.walls[top];
    const bool in = g >= 0 && s.grids[static_cast<size_t>(g)].first_id >= 0;
    r.insert(r.end(), {shear_disp(s), f, f / A, std::isfinite(z0) ? w.point.z - z0 : 0.0,
                       w.active ? prep::plate_stress(s, top, A) : 0.0,
                       in ? -clamp_force(s, static_cast<size_t>(g), clamp).x : 0.0});
  };
}

} // namespace interlock::solver
