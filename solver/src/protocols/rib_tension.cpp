// Rib tension (ASTM D6637; seeds 002, 003): a specimen cut from the grid, gripped over a length
// at both ends along MD (x) or CMD (y); one grip held, the other moved at a constant strain
// rate until the strain limit or rupture. Force per rib and per metre against the gauge strain,
// the J2% and J5% secant stiffnesses, the peak and the strain at the peak.
#include "interlock/solver/protocols/grid_place.hpp"
#include "interlock/solver/protocols/protocol.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <set>

namespace interlock::solver {
namespace {
double comp(const Vec3& x, int k) { return x[k]; }
double comp(const V4& x, int k) { return k == 0 ? x.x : k == 1 ? x.y : x.z; }
} // namespace

void declare_rib_tension(ParamSet& p) {
  p.text("grid", "", "the [grid.NAME] to test (empty: the scene's only grid)");
  p.choice("direction", "MD", {"MD", "CMD"}, "pull along MD (x) or CMD (y)");
  p.real("cut_width", "0", Dim::Length, "mm", 0, kInf, false,
         "keep only a strip this wide around the rib line nearest the middle (single-rib specimen, "
         "e.g. 20 mm); 0: the whole grid");
  p.real("grip_length", "10", Dim::Length, "mm", 0, kInf, true, "length held by each grip");
  p.real("strain_rate", "1", Dim::Rate, "1/s", 0, kInf, true,
         "gauge strain rate (ASTM D6637: 10 %/min in the laboratory; DEM runs faster, see the "
         "rate check in docs/validation.md)");
  p.real("ramp_strain", "0.002", Dim::None, "", 0, 1, false, "the grip speed rises linearly from zero over this strain");
  p.real("max_strain", "0.15", Dim::None, "", 0, 10, true, "strain at which the test ends");
  p.real("rupture_drop", "0.5", Dim::None, "", 0, 1, true,
         "the test ends at rupture: when the force falls below this fraction of its peak");
}

void build_rib_tension(Setup& st, const Scene& sc) {
  const ParamSet& p = sc.protocol_params;
  const std::string where = sc.path + " [protocol]";
  const size_t g = grid_index(st, p.get_text("grid"), where);
  GridRecord& gr = st.grids[g];
  const Family fam = p.get_text("direction") == "MD" ? Family::MD : Family::CMD;
  const int ax = fam == Family::MD ? 0 : 1, across = 1 - ax;
  // Rib lines across the pull: the lateral positions of the ribs of this family.
  std::set<long> lines_um;
  for (const auto& r : gr.spec.ribs)
    if (r.family == fam)
      lines_um.insert(std::lround(1e6 * comp(r.start, across)));
  if (lines_um.empty())
    fail(where, "direction", p.get_text("direction"), "the grid has no ribs of this family");
  std::vector<double> lines;
  for (long u : lines_um)
    lines.push_back(1e-6 * static_cast<double>(u));
  const double pitch = lines.size() > 1 ? (lines.back() - lines.front()) / static_cast<double>(lines.size() - 1)
                                        : grid_box(gr.spec).hi[across] - grid_box(gr.spec).lo[across];
  const double cw = p.get_real("cut_width");
  if (cw > 0) {
    const GridBox b = grid_box(gr.spec);
    const double mid = 0.5 * (b.lo[across] + b.hi[across]);
    double line = lines.front();
    for (double l : lines)
      if (std::abs(l - mid) < std::abs(line - mid))
        line = l;
    gr.spec = cut(gr.spec, [&](size_t i) { return std::abs(gr.spec.spheres.pos[i][across] - line) <= cw / 2; });
    lines = {line};
  }
  if (gr.spec.spheres.size() == 0)
    fail(where, "cut_width", p.value_text("cut_width"), "keeps no spheres");
  double lo = kInf, hi = -kInf;
  for (const auto& x : gr.spec.spheres.pos)
    lo = std::min(lo, x[ax]), hi = std::max(hi, x[ax]);
  const double grip = p.get_real("grip_length"), L0 = (hi - grip) - (lo + grip);
  if (!(L0 > 0))
    fail(where, "grip_length", p.value_text("grip_length"),
         fmt::format("the grips overlap: the specimen is {:.1f} mm long", 1e3 * (hi - lo)));
  std::vector<int> moving;
  const auto held = set_clamp(gr.spec, [&](const Vec3& x) { return x[ax] < lo + grip || x[ax] > hi - grip; });
  for (int c : held)
    if (gr.spec.spheres.pos[c][ax] > hi - grip)
      moving.push_back(c);
  const double ribs = static_cast<double>(lines.size()), per_m = 1.0 / (ribs * pitch);
  st.engine.gravity = {};
  report_set(st.report, "tension.gauge_length [m]", L0);
  report_set(st.report, "tension.ribs [-]", ribs);
  report_set(st.report, "tension.rib_pitch [m]", pitch);

  const double rate = p.get_real("strain_rate"), ramp = p.get_real("ramp_strain"), emax = p.get_real("max_strain");
  const double drop = p.get_real("rupture_drop");
  const double v = rate * L0, t_ramp = 2 * ramp / rate;
  auto force = [=](const Setup& s) { // the specimen's pull on the moving grip, against the pull
    double f = 0;
    for (int c : moving)
      f -= comp(s.engine.p.force[s.engine.p.index_of[s.grids[g].first_id + c]], ax);
    return f;
  };
  auto strain = [=](const Setup& s) {
    double d = 0;
    for (int c : moving)
      d += comp(s.engine.p.pos[s.engine.p.index_of[s.grids[g].first_id + c]], ax) - s.grids[g].spec.spheres.pos[c][ax];
    return d / static_cast<double>(moving.size()) / L0;
  };
  Stage s;
  s.name = "pull";
  s.max_duration = t_ramp + (emax - std::min(ramp, emax)) / rate;
  s.enter = [=](Setup& su) {
    su.insert_grid(g, {});
    su.retime("pull");
  };
  s.control = [=](Setup& su, double t) {
    const double vv = ramp_speed(v, t_ramp, t + su.engine.dt);
    set_clamp_velocity(su, g, moving, {ax == 0 ? vv : 0.0, ax == 1 ? vv : 0.0, 0, 0});
    const double f = force(su) / ribs, e = strain(su);
    auto& R = su.report;
    if (f > report_get(R, "tension.peak_force_per_rib [N]", -kInf)) {
      report_set(R, "tension.peak_force_per_rib [N]", f);
      report_set(R, "tension.peak_force_per_m [N/m]", f * ribs * per_m);
      report_set(R, "tension.strain_at_peak [-]", e);
    }
    static const std::pair<double, const char*> secants[] = {{0.02, "tension.J2% [N/m]"}, {0.05, "tension.J5% [N/m]"}};
    for (const auto& [at, key] : secants) // secant stiffness where the strain first passes `at`
      if (e >= at && !std::isfinite(report_get(R, key)))
        report_set(R, key, f * ribs * per_m / e);
  };
  s.done = [=](const Setup& su) { // rupture; not while the grip is still speeding up
    const double peak = report_get(su.report, "tension.peak_force_per_rib [N]", 0);
    return peak > 0 && force(su) / ribs < drop * peak && strain(su) > ramp;
  };
  s.leave = [=](Setup& su) {
    report_set(su.report, "tension.final_strain [-]", strain(su));
    report_set(su.report, "tension.bonds_broken [-]", su.engine.bonds_broken);
    report_set(su.report, "tension.strain_rate [1/s]", rate);
  };
  st.stages.push_back(s);
  st.extra_series = {"tension.strain [-]", "tension.force [N]", "tension.force_per_rib [N]", "tension.force_per_m [N/m]"};
  st.extra_row = [=](const Setup& su, std::vector<double>& r) {
    const bool in = su.grids[g].first_id >= 0;
    const double f = in ? force(su) : 0;
    r.insert(r.end(), {in ? strain(su) : 0.0, f, f / ribs, f * per_m});
  };
}

} // namespace interlock::solver
