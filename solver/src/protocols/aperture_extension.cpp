// Two-aperture extension (seeds 000, 001): a specimen two apertures long in MD and one wide,
// held at the middle of one end transverse rib and pulled in MD at the middle of the other.
// The end ribs bend, the longitudinal ribs are drawn inwards and rotate, the middle transverse
// rib is squeezed and curls upwards. Force against grip displacement, the middle rib's buckling
// height hf above its junctions, hf over the junctions' distance d (seed 001) and over the
// junction spacing (seed 000), read where the force first passes `report_force`.
#include "interlock/solver/protocols/grid_place.hpp"
#include "interlock/solver/protocols/layered.hpp"
#include "interlock/solver/protocols/protocol.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <map>

namespace interlock::solver {
namespace {
constexpr double kPi = 3.14159265358979323846;
} // namespace

void declare_aperture_extension(ParamSet& p) {
  p.text("grid", "", "the [grid.NAME] to test, two apertures along MD (x) and one along CMD (gridgen --apertures 2x1)");
  p.real("grip_width", "20", Dim::Length, "mm", 0, kInf, true, "width of each grip around the middle of an end transverse rib");
  p.real("grip_length", "10", Dim::Length, "mm", 0, kInf, true, "depth of each grip from the specimen's end along MD");
  p.real("pull_rate", "20", Dim::Velocity, "mm/s", 0, kInf, true, "speed of the moving grip after the ramp");
  p.real("ramp", "0.5", Dim::Length, "mm", 0, kInf, false, "the speed rises linearly from zero over this displacement");
  p.real("max_force", "0.35", Dim::Force, "kN", 0, kInf, true, "the test ends when the force reaches this");
  p.real("max_displacement", "40", Dim::Length, "mm", 0, kInf, true, "or when the grip has moved this far");
  p.real("report_force", "0.28", Dim::Force, "kN", 0, kInf, true,
         "the deformation is reported where the force first passes this (seed 000: 0.28 kN; seed 001: 0.25 kN)");
  p.real("imperfection", "0.5", Dim::Length, "mm", 0, kInf, false,
         "initial upward bow of the middle transverse rib at its middle (a cosine between its junctions): "
         "it picks the buckling direction, as the manufactured rib's curl does in the laboratory");
}

void build_aperture_extension(Setup& st, const Scene& sc) {
  const ParamSet& p = sc.protocol_params;
  const std::string where = sc.path + " [protocol]";
  const size_t g = grid_index(st, p.get_text("grid"), where);
  GridRecord& gr = st.grids[g];
  Specimen& sp = gr.spec;
  // Junction columns along x; the middle one carries the transverse rib that buckles.
  std::map<long, int> columns;
  for (const auto& j : sp.junctions)
    ++columns[std::lround(1e5 * j.centre[0])];
  if (columns.size() != 3)
    fail(where, "grid", p.get_text("grid"),
         fmt::format("has {} junction columns along MD: the test needs two apertures (gridgen --apertures 2x1)", columns.size()));
  const double xm = 1e-5 * static_cast<double>(std::next(columns.begin())->first);
  int rib = -1;
  for (size_t r = 0; r < sp.ribs.size(); ++r)
    if (sp.ribs[r].family == Family::CMD && std::abs(sp.ribs[r].start[0] - xm) < 1e-4 && sp.ribs[r].junction_a >= 0 &&
        sp.ribs[r].junction_b >= 0 && rib < 0)
      rib = static_cast<int>(r);
  if (rib < 0)
    fail(where, "grid", p.get_text("grid"), "has no transverse rib between two junctions in its middle column");
  const int ja = sp.ribs[rib].junction_a, jb = sp.ribs[rib].junction_b;
  const double spacing = std::abs(sp.junctions[jb].centre[1] - sp.junctions[ja].centre[1]);
  std::vector<int> rib_s, ja_s, jb_s;
  const double amp = p.get_real("imperfection"), y0 = sp.junctions[ja].centre[1];
  for (size_t i = 0; i < sp.spheres.size(); ++i) {
    const auto& t = sp.spheres.tag[i];
    if (t.kind == ElementKind::Rib && t.element == rib) {
      rib_s.push_back(static_cast<int>(i));
      const double s = (sp.spheres.pos[i][1] - y0) / (sp.junctions[jb].centre[1] - y0);
      sp.spheres.pos[i][2] += amp * 0.5 * (1 - std::cos(2 * kPi * std::clamp(s, 0.0, 1.0)));
    }
    if (t.kind == ElementKind::Junction && t.element == ja)
      ja_s.push_back(static_cast<int>(i));
    if (t.kind == ElementKind::Junction && t.element == jb)
      jb_s.push_back(static_cast<int>(i));
  }
  const GridBox b = grid_box(sp);
  const double yc = 0.5 * (b.lo[1] + b.hi[1]), gw = p.get_real("grip_width"), gl = p.get_real("grip_length");
  if (gw > b.hi[1] - b.lo[1])
    fail(where, "grip_width", p.value_text("grip_width"), "wider than the specimen");
  std::vector<int> moving;
  const auto held = set_clamp(sp, [&](const Vec3& x) {
    return std::abs(x[1] - yc) < gw / 2 && (x[0] < b.lo[0] + gl || x[0] > b.hi[0] - gl);
  });
  for (int c : held)
    if (sp.spheres.pos[c][0] > b.hi[0] - gl)
      moving.push_back(c);
  if (moving.empty() || moving.size() == held.size())
    fail(where, "grip_length", p.value_text("grip_length"), "a grip holds no sphere");
  st.engine.gravity = {};
  report_set(st.report, "extension.junction_spacing [m]", spacing);

  auto mean_of = [](const Setup& s, size_t gi, const std::vector<int>& idx, int k) {
    double m = 0;
    for (int c : idx) {
      const V4& x = s.engine.p.pos[s.engine.p.index_of[s.grids[gi].first_id + c]];
      m += k == 0 ? x.x : k == 1 ? x.y : x.z;
    }
    return m / static_cast<double>(idx.size());
  };
  // hf: the rib's highest sphere above the mean height of its two junctions; d: their distance.
  auto rise = [=](const Setup& s) {
    double top = -kInf;
    for (int c : rib_s)
      top = std::max(top, s.engine.p.pos[s.engine.p.index_of[s.grids[g].first_id + c]].z);
    return top - 0.5 * (mean_of(s, g, ja_s, 2) + mean_of(s, g, jb_s, 2));
  };
  auto jdist = [=](const Setup& s) {
    const double dx = mean_of(s, g, ja_s, 0) - mean_of(s, g, jb_s, 0), dy = mean_of(s, g, ja_s, 1) - mean_of(s, g, jb_s, 1);
    return std::hypot(dx, dy);
  };
  auto force = [=](const Setup& s) { return -clamp_force(s, g, moving).x; };
  auto disp = [=](const Setup& s) { return clamp_displacement(s, g, moving).x; };
  const double v = p.get_real("pull_rate"), ramp = p.get_real("ramp"), fmax = p.get_real("max_force");
  const double dmax = p.get_real("max_displacement"), fr = p.get_real("report_force");
  const double t_ramp = ramp > 0 ? 2 * ramp / v : 0;
  Stage s;
  s.name = "pull";
  s.max_duration = t_ramp + (dmax - std::min(ramp, dmax)) / v;
  s.enter = [=](Setup& su) {
    su.insert_grid(g, {});
    su.retime("pull");
  };
  s.control = [=](Setup& su, double t) {
    set_clamp_velocity(su, g, moving, {ramp_speed(v, t_ramp, t + su.engine.dt), 0, 0, 0});
    const double f = force(su);
    auto& R = su.report;
    if (f >= fr && !std::isfinite(report_get(R, "extension.rise [m]"))) {
      const double h = rise(su), d = jdist(su);
      report_set(R, "extension.rise [m]", h);
      report_set(R, "extension.hf_over_d [-]", h / d);
      report_set(R, "extension.rise_over_spacing [-]", h / spacing);
      report_set(R, "extension.junction_distance [m]", d);
      report_set(R, "extension.displacement_at_report_force [m]", disp(su));
    }
  };
  s.done = [=](const Setup& su) { return force(su) >= fmax; };
  s.leave = [=](Setup& su) {
    set_clamp_velocity(su, g, moving, {});
    report_set(su.report, "extension.final_force [N]", force(su));
    report_set(su.report, "extension.final_displacement [m]", disp(su));
    report_set(su.report, "extension.final_rise [m]", rise(su));
    report_set(su.report, "extension.report_force [N]", fr);
  };
  st.stages.push_back(s);
  st.extra_series = {"extension.displacement [m]", "extension.force [N]", "extension.rise [m]",
                     "extension.junction_distance [m]", "extension.hf_over_d [-]"};
  st.extra_row = [=](const Setup& su, std::vector<double>& r) {
    if (su.grids[g].first_id < 0) {
      r.insert(r.end(), {0.0, 0.0, 0.0, 0.0, 0.0});
      return;
    }
    const double h = rise(su), d = jdist(su);
    r.insert(r.end(), {disp(su), force(su), h, d, h / d});
  };
}

} // namespace interlock::solver
