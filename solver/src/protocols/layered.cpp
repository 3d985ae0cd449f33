#include "interlock/solver/protocols/layered.hpp"

#include "interlock/core/error.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace interlock::solver::prep {

namespace {
constexpr const char* kRestT = "normal.load.window_start_time [s]";
constexpr const char* kRestZ = "normal.load.window_start_z [m]";
} // namespace

double plan_area(const V4& lo, const V4& hi) { return (hi.x - lo.x) * (hi.y - lo.y); }

double plate_stress(const Setup& st, size_t plate, double area) {
  const Wall& w = st.engine.walls[plate];
  return -dot(w.force, w.normal) / area;
}

void declare_normal_load(ParamSet& p, const char* stress_default, const char* stress_doc) {
  p.real("normal_stress", stress_default, Dim::Stress, "kPa", 0, kInf, true, stress_doc);
  p.choice("plate", "servo", {"servo", "weight"},
           "servo: the top plate servos to the normal stress (seeds 000, 001); weight: it is a dead weight "
           "of that stress on the specimen, a surcharge plate (seed 002), free to settle and to rise");
  p.real("plate_mass", "0", Dim::Mass, "kg", 0, kInf, false,
         "plate = weight: the plate's mass (0: the load's own, stress x area / 9.81 m/s2); the run's "
         "density scaling multiplies it like the spheres'");
  p.real("servo_gain", "2e-6", Dim::None, "", 0, kInf, true, "top plate servo gain, m/s per Pa");
  p.real("servo_max_speed", "0.05", Dim::Velocity, "m/s", 0, kInf, true, "top plate servo speed limit");
  p.real("stress_tolerance", "0.03", Dim::None, "", 0, 1, true,
         "the loading stage ends when the plate stress is within this fraction of the target");
  p.real("normal_load_time", "0", Dim::Time, "s", 0, kInf, false,
         "the loading stage's longest duration in simulated time (0: the preparation's deposit_time + "
         "settle_time, scaled like them); a dead weight on a loose specimen settles for longer");
  p.real("plate_rest_speed", "0", Dim::Velocity, "mm/s", 0, kInf, false,
         "plate = weight: the loading stage ends only once the plate settled slower than this over "
         "the last plate_rest_window (0: not asked; the stress and the unbalanced force ratio alone)");
  p.real("plate_rest_window", "1", Dim::Time, "s", 0, kInf, true,
         "plate = weight: the window of simulated time over which plate_rest_speed is measured");
}

NormalLoad read_normal_load(const ParamSet& p) {
  NormalLoad n;
  n.stress = p.get_real("normal_stress");
  n.tolerance = p.get_real("stress_tolerance");
  n.gain = p.get_real("servo_gain");
  n.max_speed = p.get_real("servo_max_speed");
  n.weight = p.get_text("plate") == "weight";
  n.mass = p.get_real("plate_mass");
  n.max_time = p.get_real("normal_load_time");
  n.rest_speed = p.get_real("plate_rest_speed");
  n.rest_window = p.get_real("plate_rest_window");
  return n;
}

Stage normal_load(const NormalLoad& n, const SpecimenKeys& k) {
  Stage s;
  s.name = "normal.load";
  s.max_duration = n.max_time > 0 ? n.max_time : k.settle_time + k.deposit_time;
  s.min_duration = 0.02;
  s.enter = [=](Setup& st) {
    Wall& w = st.engine.walls[n.plate];
    w.servo_target = n.stress;
    w.servo_area = n.area;
    if (n.weight) {
      make_dead_weight(w, n.stress * n.area, n.mass, st.density_scaling);
      report_set(st.report, "normal.load.start_time [s]", st.engine.time);
      return;
    }
    w.servo = true;
    w.servo_gain = n.gain;
    w.servo_max_speed = n.max_speed;
  };
  auto on_target = [n](double stress) { return std::abs(stress - n.stress) < n.tolerance * n.stress; };
  // The servo's stress is the plate's now; a dead weight's the mean since the stage began, which
  // its motion gives exactly (M dv/dt = load - push: the mean push is load - M v / t; it reaches
  // the load when the plate has come to rest on the specimen), as its push rattles.
  auto stress_of = [n](const Setup& st) {
    const Wall& w = st.engine.walls[n.plate];
    if (!n.weight)
      return plate_stress(st, n.plate, n.area);
    const double t = st.engine.time - report_get(st.report, "normal.load.start_time [s]");
    return t > 0 ? (w.load - w.mass * dot(w.velocity, w.normal) / t) / n.area : 0.0;
  };
  // A dead weight may sit on its target on average and the ratio dip below ubf while the specimen
  // still settles under it (a loose clump packing for tens of seconds): with rest_speed set the
  // stage also waits for the plate's settling over the last whole window to fall below it. The
  // window's start is kept in the report, so a resumed run measures the same windows.
  const bool rest = n.weight && n.rest_speed > 0;
  if (rest)
    s.control = [n](Setup& st, double) {
      const double t = st.engine.time, z = st.engine.walls[n.plate].point.z;
      const double t0 = report_get(st.report, kRestT, -1.0);
      if (t0 < 0 || t - t0 >= n.rest_window) {
        if (t0 >= 0)
          report_set(st.report, "normal.load.settling_speed [m/s]", (report_get(st.report, kRestZ) - z) / (t - t0));
        report_set(st.report, kRestT, t);
        report_set(st.report, kRestZ, z);
      }
    };
  s.done = [=](const Setup& st) {
    if (rest && !(std::abs(report_get(st.report, "normal.load.settling_speed [m/s]", kInf)) < n.rest_speed))
      return false;
    return on_target(stress_of(st)) && st.engine.unbalanced_force_ratio() < k.ubf;
  };
  s.leave = [=](Setup& st) {
    const double m = report_get(st.report, "lower.mass [kg]") + report_get(st.report, "upper.mass [kg]");
    const double z = st.engine.walls[n.plate].point.z;
    report_state_volume(st, "specimen", z, n.volume(z), m, k.solid_density, layers_clump_volume(st.report));
    const double stress = stress_of(st);
    report_set(st.report, "specimen.plate_stress [Pa]", stress);
    // 0 when the stage ended by its time limit with the plate off the target (the test then
    // starts under another stress than asked for).
    report_set(st.report, "normal.load.target_reached [-]", on_target(stress) ? 1 : 0);
    report_set(st.report, "pull.plate_z0 [m]", z);
  };
  return s;
}

Wall plane_wall(const std::string& name, const V4& point, const V4& normal, int material) {
  Wall w;
  w.name = name;
  w.point = point;
  w.normal = normal;
  w.material = material;
  return w;
}

Wall rect_wall(const std::string& name, const V4& centre, const V4& normal, const V4& u, double half_u,
               double half_v, int material) {
  Wall w = plane_wall(name, centre, normal, material);
  w.u = u;
  w.v = cross(normal, u);
  w.half_u = half_u;
  w.half_v = half_v;
  return w;
}

void add_layered_stages(Setup& st, const Layered& l, const SpecimenKeys& k,
                        std::shared_ptr<const ClumpLibrary> lib, const std::string& where) {
  const int am = st.material_id(k.agg_material, where);
  const double mu = st.engine.table.get(am, am).mu, mu_r = st.engine.table.get(am, am).mu_r;
  const double rho_d = k.dry_density > 0 ? k.dry_density : 0.6 * k.solid_density;
  // A grid grown into the finished specimen leaves the layers as the aggregate alone's.
  const bool grow = k.grid_grow && l.grid >= 0;
  const double z_low = l.level - l.gap, z_up = l.level + l.gap;
  constexpr double pi = 3.14159265358979323846;
  auto area = [=](const V4& lo, const V4& hi) { return l.radius > 0 ? pi * l.radius * l.radius : plan_area(lo, hi); };
  // The compaction plate's longest way down: from the top of the pour (a layer of height h
  // poured at porosity0, doubled: the pour grows upwards when the bounding spheres do not fit)
  // to the floor.
  auto travel = [=](double h) { return 2 * rho_d * h / k.solid_density / (1 - k.porosity0) + k.grading.dmax(); };
  auto fill_part = [=](Setup& s, const std::string& name, V4 lo, V4 hi, std::uint64_t seed, size_t plate) {
    const double A = area(lo, hi);
    const double solid = rho_d * A * (hi.z - lo.z) / k.solid_density;
    hi.z = lo.z + solid / ((1 - k.porosity0) * A);
    const auto r = fill(s, *lib, k, lo, hi, seed, l.radius);
    report_set(s.report, name + ".mass [kg]", r.mass);
    report_set(s.report, name + ".clumps [-]", static_cast<double>(r.clumps));
    report_set(s.report, name + ".initial_porosity [-]", r.porosity);
    if (std::isfinite(r.clump_volume))
      report_set(s.report, name + ".clump_volume [m3]", r.clump_volume);
    Wall& w = s.engine.walls[plate];
    w.active = true;
    w.point.z = r.top + 1e-3;
    set_friction(s, am, mu * k.prep_mu_factor, mu_r * k.prep_mu_factor);
    s.retime(name);
  };
  V4 lo1 = l.lower_lo, hi1 = l.lower_hi, lo2 = l.upper_lo, hi2 = l.upper_hi;
  lo1.z = 0;
  hi1.z = z_low;
  lo2.z = z_up;
  hi2.z = l.top;
  const auto seed = static_cast<std::uint64_t>(k.seed);

  Stage s1 = settle("lower.deposit", k.deposit_time, 0.05, k.ubf);
  s1.enter = [=](Setup& s) { fill_part(s, "lower", lo1, hi1, seed, l.lid); };
  st.stages.push_back(s1);
  st.stages.push_back(compact("lower.compact", l.lid, 0, area(lo1, hi1), "lower", k, travel(hi1.z - lo1.z)));

  Stage s3 = settle("upper.deposit", k.deposit_time, 0.05, k.ubf);
  s3.enter = [=](Setup& s) {
    Wall& lid = s.engine.walls[l.lid];
    lid.velocity = {};
    report_set(s.report, "lower.lid_z [m]", lid.point.z);
    if (lid.point.z > z_low + 1e-3)
      fail(where, "dry_density", fmt::format("{:g}", k.dry_density),
           fmt::format("the lower layer could not be compacted to the interface (the lid stopped at "
                       "z = {:.1f} mm, above {:.1f} mm, reaching {:.0f} kg/m3): raise compact_cap or "
                       "deposit_time, or lower dry_density",
                       1e3 * lid.point.z, 1e3 * z_low, report_get(s.report, "lower.compact.dry_density [kg/m3]")));
    for (size_t w : l.on_insert_off)
      s.engine.walls[w].active = false;
    for (size_t w : l.on_insert_on)
      s.engine.walls[w].active = true;
    if (l.grid >= 0 && !grow)
      s.insert_grid(static_cast<size_t>(l.grid), l.grid_offset);
    fill_part(s, "upper", lo2, hi2, seed + 7919, l.top_plate);
  };
  st.stages.push_back(s3);
  // With the walls gone before it, the plate presses the upper particles into the grid's
  // apertures and the lower layer's surface, and compacts the whole specimen to dry_density: the
  // slab between the layers (2 gap high, over the lower plan) is filled from above, so the upper
  // layer's mass counts from z = level - gap * (lower plan / upper plan) (z_low with equal plans).
  const double floor_up = k.walls_off_before_compaction ? l.level - l.gap * area(lo1, hi1) / area(lo2, hi2) : z_up;
  Stage s4 = compact("upper.compact", l.top_plate, floor_up, area(lo2, hi2), "upper", k, travel(hi2.z - lo2.z));
  if (k.walls_off_before_compaction) {
    s4.enter = [=, enter = s4.enter](Setup& s) {
      for (size_t w : l.removed)
        s.engine.walls[w].active = false;
      enter(s);
    };
  }
  st.stages.push_back(s4);

  Stage s5 = settle("walls.removed", k.settle_time, 0.05, k.ubf);
  s5.enter = [=](Setup& s) {
    for (size_t w : l.removed)
      s.engine.walls[w].active = false;
    for (size_t w : l.removed_after)
      s.engine.walls[w].active = false;
    set_friction(s, am, mu, mu_r);
    s.retime("walls.removed");
  };
  st.stages.push_back(s5);
}

Stage grid_grow(const Layered& l, const SpecimenKeys& k, std::function<void(Setup&)> load) {
  constexpr double f0 = 0.02; // the radii's start, a fraction of their own
  const size_t g = static_cast<size_t>(l.grid);
  const double T = k.grow_time;
  auto set_radii = [g](Setup& st, double f) {
    const GridRecord& gr = st.grids[g];
    for (size_t c = 0; c < gr.spec.spheres.size(); ++c)
      st.engine.p.pos[st.engine.p.index_of[gr.first_id + static_cast<int>(c)]].w = f * gr.spec.spheres.radius[c];
    st.engine.radii_changed();
  };
  Stage s;
  s.name = "grid.grow";
  s.min_duration = T;
  s.max_duration = T + k.settle_time;
  s.enter = [=](Setup& st) {
    st.insert_grid(g, l.grid_offset);
    st.retime("grid.grow"); // at the grid's own radii
    set_radii(st, f0);
    st.engine.rebuild();
    load(st); // the specimen's loads on while the aggregate makes room
  };
  s.control = [=](Setup& st, double t) {
    if (t > T + st.engine.dt)
      return;
    set_radii(st, f0 + (1 - f0) * std::min(1.0, t / T));
    // The neighbour and wall lists hold pairs within the skin of each other: made again whenever
    // the radii grew by a sixteenth of it (by the stage's time, so a resumed run makes them at the
    // same steps), so a pair closes in by at most that much more than the lists allow for.
    double rmax = 0;
    for (double r : st.grids[g].spec.spheres.radius)
      rmax = std::max(rmax, r);
    const double tau = T * st.engine.nl.skin / (16 * (1 - f0) * rmax);
    if (std::floor(t / tau) != std::floor((t - st.engine.dt) / tau))
      st.engine.rebuild();
  };
  s.done = [=](const Setup& st) { return st.engine.unbalanced_force_ratio() < k.ubf; };
  s.leave = [](Setup& st) {
    report_set(st.report, "grid.grow.unbalanced_force_ratio [-]", st.engine.unbalanced_force_ratio());
    report_set(st.report, "grid.grow.end_time [s]", st.engine.time);
  };
  return s;
}

} // namespace interlock::solver::prep
