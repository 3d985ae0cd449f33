// Repeated-load triaxial (seed 004): a cylinder `radius` x `height` on a rigid base, confined by
// a membrane of rigid segments (`layers` x `segments`) that move radially only, each servoed to
// the confining stress, and loaded by a top platen servoed to the confining stress plus a
// haversine deviator (`load_time` of load, `rest_time` of rest) for `cycles` cycles; a grid at
// `grid_level` or none. The specimen is built in two layers around the grid level as in the
// pullout (protocols/layered); a mould above the membrane holds the loose fill and goes after
// compaction. Reports the permanent settlement and axial strain at the end of every cycle. With
// loading = "monotonic" the platen instead moves down at a constant axial rate under the same
// confinement (a drained compression test: the specimen's strength and friction angle, the
// quantity a clump model is calibrated to), and the peak deviator, the strain at it, the peak
// friction angle and the volumetric strain are reported.
#include "interlock/solver/protocols/grid_place.hpp"
#include "interlock/solver/protocols/layered.hpp"
#include "interlock/solver/protocols/protocol.hpp"

#include "interlock/core/error.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace interlock::solver {
namespace {
constexpr double kPi = 3.14159265358979323846;
} // namespace

void declare_triaxial(ParamSet& p) {
  prep::declare_specimen(p);
  p.text("grid", "", "the [grid.NAME] at grid_level, cut to a disc inside the membrane (empty: the scene's only "
                     "grid; \"none\" or no grid section: unreinforced)");
  p.text("protective_material", "wall", "material of the two protective walls around the grid");
  p.text("membrane_material", "membrane", "material of the membrane segments (seed 004: frictionless against ballast)");
  p.real("radius", "152.5", Dim::Length, "mm", 0, kInf, true, "specimen radius (seed 004: 305 mm diameter)");
  p.real("height", "610", Dim::Length, "mm", 0, kInf, true, "specimen height (seed 004: 610 mm)");
  p.integer("layers", 8, 1, 1000, "membrane segment layers along the height (seed 004: 8)");
  p.integer("segments", 12, 3, 1000, "membrane segments around the circumference (seed 004: 12)");
  p.real("grid_level", "0.5", Dim::None, "", 0.1, 0.9, false, "grid height as a fraction of the specimen height");
  p.real("protective_gap", "1", Dim::Length, "mm", 0, kInf, false, "clearance between the grid and the protective walls");
  p.real("grid_clearance", "5", Dim::Length, "mm", 0, kInf, false, "the grid is cut to a disc this much inside the membrane");
  p.real("confining_stress", "34.5", Dim::Stress, "kPa", 0, kInf, true, "confining stress of the membrane (seed 004: 34.5 kPa)");
  p.real("membrane_gain", "1e-6", Dim::None, "", 0, kInf, true, "membrane segment servo gain, m/s per Pa");
  p.real("membrane_max_speed", "0.05", Dim::Velocity, "m/s", 0, kInf, true, "membrane segment servo speed limit");
  p.real("deviator", "172.3", Dim::Stress, "kPa", 0, kInf, true, "haversine deviator stress amplitude (seed 004: 172.3 kPa)");
  p.real("load_time", "0.4", Dim::Time, "s", 0, kInf, true, "haversine load pulse duration (seed 004: 0.4 s)");
  p.real("rest_time", "0.6", Dim::Time, "s", 0, kInf, false, "rest between pulses (seed 004: 0.6 s)");
  p.integer("cycles", 20, 1, 1000000, "load cycles (seed 004: 100 in DEM, 10,000 in the laboratory)");
  p.choice("loading", "cyclic", {"cyclic", "monotonic"},
           "cyclic: the haversine deviator pulses (seed 004); monotonic: the platen moves down at axial_rate to "
           "axial_strain under the same confinement (the strength test a clump model is calibrated to)");
  p.real("axial_rate", "2.5", Dim::Velocity, "mm/s", 0, kInf, true,
         "monotonic loading: platen speed after the ramp (the small example: 2.5 mm/s is quasi-static, "
         "docs/validation.md)");
  p.real("axial_ramp", "0.5", Dim::Length, "mm", 0, kInf, false,
         "monotonic loading: the platen speed rises linearly from zero over this displacement");
  p.real("axial_strain", "0.08", Dim::None, "", 0, 0.5, true, "monotonic loading: the test ends at this axial strain");
  p.real("peak_window", "0.003", Dim::None, "", 0, 0.5, false,
         "monotonic loading: the deviator is averaged over this much axial strain before its peak is taken");
  p.choice("platen", "load", {"load", "servo"},
           "cyclic loading: load: the platen is loaded by the confining stress plus the haversine on the "
           "membrane's cross-section as a force, a stress-controlled actuator as in seed 004's test, moving "
           "under it and the specimen's push with platen_mass; servo: the platen servos to that stress (its "
           "gain capped by its contacts' stiffness over the step, so a fast pulse lags and a specimen at "
           "failure settles the faster the shorter the step: compare runs of different steps under load)");
  p.real("platen_mass", "3.5", Dim::Mass, "kg", 0, kInf, false,
         "platen = load: the platen's mass (3.5: a 150 mm steel platen 25 mm thick; 0: its confining "
         "load's own, load / 9.81 m/s2); the run's density scaling multiplies it like the spheres'");
  p.real("load_mass_scaling", "0", Dim::None, "", 0, kInf, false,
         "the grid material's mass scaling from the loading on (the first cycle or the compression; 0: keep "
         "the scene's): a heavy grid speeds up the preparation, a light one keeps the pulses free of its "
         "inertia");
  p.real("platen_gain", "4e-6", Dim::None, "", 0, kInf, true, "top platen servo gain, m/s per Pa");
  p.real("platen_max_speed", "0.1", Dim::Velocity, "m/s", 0, kInf, true, "top platen servo speed limit");
  p.real("stress_tolerance", "0.05", Dim::None, "", 0, 1, true,
         "confinement ends when the platen and the mean membrane stress are within this fraction of the target");
}

namespace {
// Monotonic loading: the platen moves down at axial_rate (ramped from zero) under the membrane's
// servoed confinement until the axial strain reaches axial_strain. The deviator and the radial
// stress are averaged exponentially over peak_window of axial strain; their peak gives the peak
// friction angle, sin(phi) = (s1 - s3) / (s1 + s3).
template <class Axial, class Radial, class Volume>
void add_compression(Setup& st, const ParamSet& p, size_t top, double H, double s3_target, Axial axial, Radial radial,
                     Volume volume) {
  const double v = p.get_real("axial_rate"), ramp = p.get_real("axial_ramp"), eps_end = p.get_real("axial_strain");
  const double t_ramp = ramp > 0 ? 2 * ramp / v : 0, t_avg = p.get_real("peak_window") * H / v;
  auto strain = [=](const Setup& s) {
    return (report_get(s.report, "cycles.platen_z0 [m]") - s.engine.walls[top].point.z) /
           report_get(s.report, "specimen.height [m]");
  };
  Stage cs;
  cs.name = "compress";
  // Ends on the strain reached (the specimen's height is known once confined); the duration
  // allows for a specimen up to twice the nominal height.
  cs.max_duration = t_ramp + 2 * eps_end * H / v;
  cs.enter = [=](Setup& s) {
    Wall& w = s.engine.walls[top];
    w.servo = false;
    report_set(s.report, "compression.smoothed_deviator [Pa]", axial(s) - radial(s));
    report_set(s.report, "compression.smoothed_radial [Pa]", radial(s));
  };
  cs.control = [=](Setup& s, double t) {
    s.engine.walls[top].velocity = {0, 0, -ramp_speed(v, t_ramp, t + s.engine.dt), 0};
    const double a = t_avg > 0 ? std::min(1.0, s.engine.dt / t_avg) : 1.0;
    const double r = radial(s);
    const double qa = report_get(s.report, "compression.smoothed_deviator [Pa]") * (1 - a) +
                      a * (axial(s) - r);
    const double ra = report_get(s.report, "compression.smoothed_radial [Pa]") * (1 - a) + a * r;
    report_set(s.report, "compression.smoothed_deviator [Pa]", qa);
    report_set(s.report, "compression.smoothed_radial [Pa]", ra);
    if (t > t_ramp && qa > report_get(s.report, "compression.peak_deviator [Pa]", -kInf)) {
      const double h0 = report_get(s.report, "specimen.height [m]");
      report_set(s.report, "compression.peak_deviator [Pa]", qa);
      report_set(s.report, "compression.radial_stress_at_peak [Pa]", ra);
      report_set(s.report, "compression.strain_at_peak [-]", strain(s) - v * t_avg / h0);
      report_set(s.report, "compression.friction_angle [deg]", std::asin(qa / (qa + 2 * ra)) * 180 / kPi);
      report_set(s.report, "compression.volumetric_strain_at_peak [-]",
                 1 - volume(s) / report_get(s.report, "specimen.volume [m3]"));
    }
  };
  cs.done = [=](const Setup& s) { return strain(s) >= eps_end; };
  cs.leave = [=](Setup& s) {
    s.engine.walls[top].velocity = {};
    report_set(s.report, "compression.rate [m/s]", v);
    report_set(s.report, "compression.confining_stress [Pa]", s3_target);
    report_set(s.report, "compression.final_strain [-]", strain(s));
    report_set(s.report, "compression.final_deviator [Pa]", report_get(s.report, "compression.smoothed_deviator [Pa]"));
    report_set(s.report, "compression.final_volumetric_strain [-]", 1 - volume(s) / report_get(s.report, "specimen.volume [m3]"));
  };
  st.stages.push_back(cs);
}
} // namespace

void build_triaxial(Setup& st, const Scene& sc) {
  const ParamSet& p = sc.protocol_params;
  const std::string where = sc.path + " [protocol]";
  const prep::SpecimenKeys k = prep::read_specimen_keys(st, sc);
  const double R = p.get_real("radius"), H = p.get_real("height"), zg = p.get_real("grid_level") * H;
  if (k.grading.dmax() > R)
    fail(where, "d50", p.value_text("d50"), fmt::format("the largest particles are wider than the radius {:.0f} mm", 1e3 * R));
  const std::string gname = p.get_text("grid");
  const bool reinforced = gname != "none" && !st.grids.empty();
  long g = -1;
  int grid_material = -1;
  double hp = 0;
  V4 offset;
  if (reinforced) {
    g = static_cast<long>(grid_index(st, gname, where));
    GridRecord& gr = st.grids[static_cast<size_t>(g)];
    const GridBox box = grid_box(gr.spec);
    offset = {-0.5 * (box.lo[0] + box.hi[0]), -0.5 * (box.lo[1] + box.hi[1]), zg - 0.5 * (box.lo[2] + box.hi[2]), 0};
    const double rc = R - p.get_real("grid_clearance");
    gr.spec = cut(gr.spec, [&](size_t i) {
      const auto& x = gr.spec.spheres.pos[i];
      return std::hypot(x[0] + offset.x, x[1] + offset.y) + gr.spec.spheres.radius[i] < rc;
    });
    grid_material = st.material_id(gr.material, where);
    if (gr.spec.spheres.size() == 0)
      fail(where, "grid_clearance", p.value_text("grid_clearance"), "the disc cut from the grid is empty");
    if (std::min(box.hi[0] - box.lo[0], box.hi[1] - box.lo[1]) < 2 * rc)
      fail(where, "radius", p.value_text("radius"),
           fmt::format("wider than the grid ({:.0f} x {:.0f} mm): generate more apertures", 1e3 * (box.hi[0] - box.lo[0]),
                       1e3 * (box.hi[1] - box.lo[1])));
    hp = 0.5 * (box.hi[2] - box.lo[2]) + p.get_real("protective_gap");
  }

  const int wm = st.material_id(k.wall_material, where), pm = st.material_id(p.get_text("protective_material"), where);
  const int mm = st.material_id(p.get_text("membrane_material"), where);
  auto& walls = st.engine.walls;
  walls.push_back(prep::plane_wall("base", {0, 0, 0, 0}, {0, 0, 1, 0}, wm));
  const double sc_ = p.get_real("confining_stress");
  MembraneSpec ms;
  ms.name = "membrane";
  ms.radius = R;
  ms.height = H;
  ms.layers = static_cast<int>(p.get_int("layers"));
  ms.segments = static_cast<int>(p.get_int("segments"));
  ms.material = mm;
  ms.pressure = sc_;
  ms.gain = p.get_real("membrane_gain");
  ms.max_speed = p.get_real("membrane_max_speed");
  ms.servo_on = false; // held during the preparation
  const size_t mem0 = walls.size();
  add_membrane(walls, ms);
  const size_t mem1 = walls.size();
  MembraneSpec mould = ms;
  mould.name = "mould";
  mould.centre = {0, 0, H, 0};
  mould.height = 2 * H;
  mould.layers = 1;
  add_membrane(walls, mould);
  const size_t mould1 = walls.size();
  const double tall = 3 * H;
  const size_t lid = walls.size();
  walls.push_back(prep::plane_wall("lid", {0, 0, tall, 0}, {0, 0, -1, 0}, pm));
  const size_t gfloor = walls.size();
  const double hw_prep = prep::protective_half_gap(k, hp);
  walls.push_back(prep::plane_wall("grid_floor", {0, 0, zg - hw_prep, 0}, {0, 0, 1, 0}, pm));
  const size_t prot = walls.size();
  walls.push_back(prep::plane_wall("protective_upper", {0, 0, zg + hw_prep, 0}, {0, 0, 1, 0}, pm));
  const size_t top = walls.size();
  walls.push_back(prep::plane_wall("platen", {0, 0, tall, 0}, {0, 0, -1, 0}, wm));
  walls[gfloor].active = walls[prot].active = walls[top].active = false;

  prep::Layered lay;
  lay.lower_lo = lay.upper_lo = {-R, -R, 0, 0};
  lay.lower_hi = lay.upper_hi = {R, R, 0, 0};
  lay.radius = R;
  lay.level = zg;
  lay.gap = hw_prep;
  lay.top = H;
  lay.lid = lid;
  lay.top_plate = top;
  lay.grid = g;
  lay.grid_offset = offset;
  lay.on_insert_on = {gfloor, prot};
  lay.removed = {lid, gfloor, prot};
  for (size_t w = mem1; w < mould1; ++w)
    lay.removed_after.push_back(w);
  prep::add_layered_stages(st, lay, k, std::make_shared<const ClumpLibrary>(read_clumps(k.library)), where);

  const double tol = p.get_real("stress_tolerance");
  auto radial = [=](const Setup& s) { // mean membrane stress
    double sum = 0;
    for (size_t w = mem0; w < mem1; ++w)
      sum += -dot(s.engine.walls[w].force, s.engine.walls[w].normal) / s.engine.walls[w].servo_area;
    return sum / static_cast<double>(mem1 - mem0);
  };
  // The specimen's cross-section now: the membrane's (each segment's distance r from the axis;
  // the polygon of n segments at r has the area n r^2 tan(pi/n)), and its volume with the
  // platen's height. The platen's stress is taken on this cross-section (the area correction of
  // a triaxial test), for its servo as for the measured deviator.
  const double nseg = static_cast<double>(ms.segments);
  auto area = [=](const Setup& s) {
    double r2 = 0;
    for (size_t w = mem0; w < mem1; ++w) {
      const Wall& m = s.engine.walls[w];
      const double r = -(m.point.x * m.normal.x + m.point.y * m.normal.y);
      r2 += r * r;
    }
    return nseg * std::tan(kPi / nseg) * r2 / static_cast<double>(mem1 - mem0);
  };
  auto volume = [=](const Setup& s) { return area(s) * s.engine.walls[top].point.z; };
  auto axial = [=](const Setup& s) { return prep::plate_stress(s, top, area(s)); };
  const double pg = p.get_real("platen_gain"), pv = p.get_real("platen_max_speed");
  Stage conf;
  conf.name = "confine";
  conf.max_duration = k.settle_time + k.deposit_time;
  conf.min_duration = 0.02;
  conf.enter = [=](Setup& s) {
    for (size_t w = mem0; w < mem1; ++w)
      s.engine.walls[w].servo = true;
    Wall& t = s.engine.walls[top];
    t.servo = true;
    t.servo_target = sc_;
    t.servo_area = area(s);
    t.servo_gain = pg;
    t.servo_max_speed = pv;
  };
  conf.done = [=](const Setup& s) {
    return std::abs(axial(s) - sc_) < tol * sc_ && std::abs(radial(s) - sc_) < tol * sc_ &&
           s.engine.unbalanced_force_ratio() < k.ubf;
  };
  conf.leave = [=](Setup& s) {
    const double z = s.engine.walls[top].point.z;
    const double m = report_get(s.report, "lower.mass [kg]") + report_get(s.report, "upper.mass [kg]");
    prep::report_state_volume(s, "specimen", z, volume(s), m, k.solid_density, prep::layers_clump_volume(s.report));
    report_set(s.report, "specimen.platen_stress [Pa]", axial(s));
    report_set(s.report, "specimen.radial_stress [Pa]", radial(s));
    report_set(s.report, "cycles.platen_z0 [m]", z);
    report_set(s.report, "specimen.volume [m3]", volume(s));
    if (grid_material >= 0) // a scaled grid's inertia against the aggregate's (docs/validation.md)
      report_set(s.report, "specimen.grid_inertia_ratio [-]", s.inertia_ratio(grid_material));
  };
  if (g >= 0 && k.grid_grow)
    st.stages.push_back(prep::grid_grow(lay, k, conf.enter));
  st.stages.push_back(conf);

  const bool monotonic = p.get_text("loading") == "monotonic";
  if (monotonic)
    add_compression(st, p, top, H, sc_, axial, radial, volume);

  const double q = p.get_real("deviator"), tl = p.get_real("load_time"), tr = p.get_real("rest_time");
  const bool load_platen = p.get_text("platen") == "load";
  const double platen_mass = p.get_real("platen_mass");
  const long n = monotonic ? 0 : p.get_int("cycles");
  auto target_q = [=](double t) { return t < tl ? 0.5 * q * (1 - std::cos(2 * kPi * t / tl)) : 0.0; };
  for (long c = 1; c <= n; ++c) {
    Stage cy;
    cy.name = fmt::format("cycle.{}", c);
    cy.max_duration = tl + tr;
    if (load_platen && c == 1)
      cy.enter = [=](Setup& s) {
        make_dead_weight(s.engine.walls[top], sc_ * area(s), platen_mass, s.density_scaling);
      };
    cy.control = [=](Setup& s, double t) {
      Wall& w = s.engine.walls[top];
      w.servo_target = sc_ + target_q(t + s.engine.dt);
      if (load_platen)
        w.load = w.servo_target * area(s);
      const double dq = axial(s) - radial(s);
      if (dq > report_get(s.report, "cycles.peak_deviator [Pa]", -kInf))
        report_set(s.report, "cycles.peak_deviator [Pa]", dq);
    };
    cy.leave = [=](Setup& s) {
      const double set = report_get(s.report, "cycles.platen_z0 [m]") - s.engine.walls[top].point.z;
      const double h0 = report_get(s.report, "specimen.height [m]");
      report_set(s.report, fmt::format("cycle.{}.settlement [m]", c), set);
      report_set(s.report, fmt::format("cycle.{}.permanent_strain [-]", c), set / h0);
      report_set(s.report, "cycles.final_settlement [m]", set);
      report_set(s.report, "cycles.done [-]", static_cast<double>(c));
    };
    st.stages.push_back(cy);
  }
  // From the confinement on the membrane spans the specimen's height, base to platen: its
  // layers share the platen's height equally, as a membrane fixed to both platens does (rigid
  // segments of a fixed height would leave the top layer above a settled platen, with the
  // top of the specimen held by part of it or by none); the platen's servo then acts on the
  // membrane's cross-section.
  const double nlayers = static_cast<double>(ms.layers);
  auto fit_membrane = [=](Setup& s) {
    const double hl = s.engine.walls[top].point.z / nlayers;
    for (size_t w = mem0; w < mem1; ++w) {
      Wall& m = s.engine.walls[w];
      m.point.z = (static_cast<double>((w - mem0) / static_cast<size_t>(ms.segments)) + 0.5) * hl;
      m.half_v = 0.5 * hl;
      m.servo_area = 4 * m.half_u * m.half_v;
    }
  };
  for (size_t k = 0; k < st.stages.size(); ++k)
    if (st.stages[k].name == "confine")
      for (size_t j = k; j < st.stages.size(); ++j) {
        auto own = st.stages[j].control;
        st.stages[j].control = [=](Setup& s, double t) {
          fit_membrane(s);
          s.engine.walls[top].servo_area = area(s);
          if (own)
            own(s, t);
        };
      }
  // The grid takes its loading mass once, as the loading starts (a stage's enter runs once, also
  // across a resume); the step follows it.
  const double load_ms = p.get_real("load_mass_scaling");
  if (g >= 0 && load_ms > 0) {
    const int gm = grid_material;
    for (auto& stage : st.stages)
      if (stage.name == "cycle.1" || stage.name == "compress") {
        stage.enter = [=, inner = stage.enter, name = stage.name](Setup& s) {
          s.rescale_material(gm, load_ms, name);
          if (inner)
            inner(s);
        };
      }
  }
  report_set(st.report, "triaxial.reinforced [-]", g >= 0 ? 1 : 0);

  st.extra_series = {"triaxial.settlement [m]", "triaxial.axial_strain [-]", "triaxial.deviator [Pa]",
                     "triaxial.deviator_target [Pa]", "triaxial.radial_stress [Pa]", "triaxial.cycle [-]",
                     "triaxial.volumetric_strain [-]"};
  st.extra_row = [=](const Setup& s, std::vector<double>& r) {
    const double z0 = report_get(s.report, "cycles.platen_z0 [m]"), h0 = report_get(s.report, "specimen.height [m]");
    const Wall& w = s.engine.walls[top];
    const bool cycling = std::isfinite(z0);
    const double set = cycling ? z0 - w.point.z : 0.0;
    const double done = report_get(s.report, "cycles.done [-]", 0);
    const double target = w.active && (w.servo || w.dead_weight()) ? w.servo_target - sc_ : 0.0;
    const double v0 = report_get(s.report, "specimen.volume [m3]", 0);
    r.insert(r.end(), {set, cycling ? set / h0 : 0.0, w.active ? axial(s) - radial(s) : 0.0,
                       target, radial(s), cycling && !monotonic ? done + 1 : 0.0,
                       cycling && v0 > 0 ? 1 - volume(s) / v0 : 0.0});
  };
}

} // namespace interlock::solver
