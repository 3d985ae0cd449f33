#include "interlock/solver/setup.hpp"

#include "interlock/solver/contact/registry.hpp"
#include "interlock/solver/effects.hpp"
#include "interlock/solver/placement.hpp"
#include "interlock/solver/protocols/protocol.hpp"

#include "interlock/core/clumps.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/specimen_io.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <unordered_map>

namespace interlock::solver {
namespace {

constexpr double kPi = 3.14159265358979323846;

V4 v4(const std::array<double, 3>& a) { return {a[0], a[1], a[2], 0}; }

std::string where(const Scene& sc, const SceneSection& s) {
  return sc.path + " [" + s.kind + "." + s.name + "]";
}

} // namespace

double report_get(const Report& r, const std::string& key, double fallback) {
  for (const auto& [k, v] : r)
    if (k == key)
      return v;
  return fallback;
}

void report_set(Report& r, const std::string& key, double value) {
  for (auto& [k, v] : r)
    if (k == key) {
      v = value;
      return;
    }
  r.emplace_back(key, value);
}

int Setup::material_id(const std::string& name, const std::string& where) const {
  for (size_t k = 0; k < materials.size(); ++k)
    if (materials[k] == name)
      return static_cast<int>(k);
  fail(where, "material", name, "no [material." + name + "] section");
}

void Setup::retime(const std::string& stage) {
  engine.rebuild();
  engine.dt = dt_fixed > 0 ? dt_fixed : engine.critical_dt(dt_safety);
  report_set(report, stage + ".dt [s]", engine.dt);
}

void Setup::scale_inertia(size_t first_sphere, size_t first_clump) {
  const double f = density_scaling;
  Particles& p = engine.p;
  for (size_t i = first_sphere; i < p.size(); ++i) {
    const double fm = p.body[i] < 0 ? mass_scaling[p.material[i]] : 1.0;
    if (f * fm == 1)
      continue;
    const double m = p.vel[i].w > 0 ? f * fm / p.vel[i].w : 0; // scaled mass
    p.vel[i].w /= f * fm;
    p.omega[i].w /= f * fm;
    p.inv_mass_c[i] /= f * fm;
    // The engine's gravity acts on the scaled mass as g / f; keep this sphere's weight real.
    if (fm != 1)
      p.fext[i] = p.fext[i] + (m * (1.0 / fm - 1.0)) * engine.gravity;
  }
  for (size_t k = first_clump; k < engine.clumps.size(); ++k) {
    auto& c = engine.clumps[k];
    c.mass *= f;
    c.inertia = f * c.inertia;
  }
}

void Setup::set_mass_scaling(int material, double factor) {
  const double old = mass_scaling[material];
  if (factor == old)
    return;
  Particles& p = engine.p;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] != material || p.body[i] >= 0 || p.vel[i].w == 0)
      continue;
    const double m_old = 1.0 / p.vel[i].w; // = m_real * density_scaling * old
    // Weight kept real: the correction m_old (1/old - 1) g_eff becomes m_new (1/factor - 1) g_eff.
    p.fext[i] = p.fext[i] + (-m_old * (1.0 / old - 1.0)) * engine.gravity;
    const double m_new = m_old * factor / old;
    p.fext[i] = p.fext[i] + (m_new * (1.0 / factor - 1.0)) * engine.gravity;
    p.vel[i].w *= old / factor;
    p.omega[i].w *= old / factor;
    p.inv_mass_c[i] *= old / factor;
  }
  mass_scaling[material] = factor;
}

void Setup::rescale_material(int material, double factor, const std::string& stage) {
  set_mass_scaling(material, factor);
  retime(stage);
  report_set(report, stage + ".inertia_ratio [-]", inertia_ratio(material));
}

double Setup::inertia_ratio(int material) const {
  const Particles& p = engine.p;
  double own = 0, rest = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.body[i] < 0 && p.vel[i].w > 0)
      (p.material[i] == material ? own : rest) += 1.0 / p.vel[i].w;
  for (const auto& c : engine.clumps)
    rest += c.mass;
  return rest > 0 ? own / rest : kInf;
}

namespace {
// Grid materials: those of the [grid.*] sections; wall materials: those of [wall.*] and
// [membrane.*] and the protocol's wall materials; the rest are aggregate (effects.hpp).
MaterialRoles material_roles(const Scene& sc, const std::map<std::string, int>& mat) {
  MaterialRoles r;
  r.grid.assign(mat.size(), 0);
  r.wall.assign(mat.size(), 0);
  auto mark = [&](std::vector<char>& v, const std::string& name) {
    auto it = mat.find(name);
    if (it != mat.end())
      v[it->second] = 1;
  };
  for (const auto* s : sc.of("grid"))
    mark(r.grid, s->params.get_text("material"));
  for (const char* kind : {"wall", "membrane"})
    for (const auto* s : sc.of(kind))
      mark(r.wall, s->params.get_text("material"));
  for (const char* key : {"wall_material", "protective_material"})
    if (sc.protocol_params.has(key))
      mark(r.wall, sc.protocol_params.get_text(key));
  return r;
}
} // namespace

void Setup::insert_grid(size_t g, const V4& offset) {
  GridRecord& gr = grids[g];
  GridPlacement gp;
  gp.offset = offset;
  gp.material = material_id(gr.material, "[grid." + gr.name + "]");
  gp.bond_tau_v = gr.bond_tau_v;
  gp.bond_prestrain = gr.bond_prestrain;
  const size_t n0 = engine.p.size();
  gr.first_id = add_grid(engine, gr.spec, gp);
  gr.offset = offset;
  scale_inertia(n0, engine.clumps.size());
  report_set(report, "grid." + gr.name + ".first_id [-]", gr.first_id);
  for (int k = 0; k < 3; ++k)
    report_set(report, "grid." + gr.name + ".offset_" + "xyz"[k] + " [m]", k == 0 ? offset.x : k == 1 ? offset.y : offset.z);
}

Setup build_setup(const Scene& sc) {
  Setup st;
  Engine& e = st.engine;
  const ParamSet& run = sc.run;
  st.duration = run.get_real("duration");
  st.frame_dt = run.get_real("frame_interval");
  st.series_dt = run.get_real("series_interval");
  st.checkpoint_dt = run.get_real("checkpoint_interval");
  // Density scaling scales inertia, not weight: the body force per unit (scaled) mass is g / f.
  e.gravity = (1.0 / run.get_real("density_scaling")) * v4(run.get_vec3("gravity"));
  e.alpha = run.get_real("local_damping");
  e.nl.skin = run.get_real("skin");
  e.threads = static_cast<int>(run.get_int("threads"));

  // Materials: declared ones, then any named by walls and bodies must exist.
  std::map<std::string, int> mat;
  std::vector<double> density;
  for (const auto* s : sc.of("material")) {
    mat[s->name] = static_cast<int>(st.materials.size());
    st.materials.push_back(s->name);
    density.push_back(s->params.get_real("density"));
  }
  st.density = density;
  for (const auto* s : sc.of("material")) {
    st.mass_scaling.push_back(s->params.get_real("mass_scaling"));
    if (st.mass_scaling.back() != 1)
      for (const auto* c : sc.of("clumps"))
        if (c->params.get_text("material") == s->name)
          fail(where(sc, *s), "mass_scaling", s->params.value_text("mass_scaling"), "not for clump materials");
  }
  st.protocol = sc.protocol;
  st.dt_fixed = run.get_real("dt");
  st.dt_safety = run.get_real("dt_safety");
  st.density_scaling = run.get_real("density_scaling");
  auto material = [&](const SceneSection& s) {
    const std::string m = s.params.get_text("material");
    auto it = mat.find(m);
    if (it == mat.end())
      fail(where(sc, s), "material", m, "no [material." + m + "] section");
    return it->second;
  };
  const int nm = static_cast<int>(st.materials.size());
  if (nm == 0)
    fail(sc.path, "no [material.NAME] section");
  e.table.resize(nm);
  std::vector<char> given(static_cast<size_t>(nm) * nm, 0);
  const SceneSection* deflt = nullptr;
  for (const auto* s : sc.of("contact")) {
    if (s->name == "default") {
      deflt = s;
      continue;
    }
    std::istringstream in(s->params.get_text("between"));
    std::string a, b;
    in >> a >> b;
    if (b.empty())
      fail(where(sc, *s), "between", s->params.get_text("between"),
           "name two materials, e.g. \"agg grid\"");
    for (const auto& m : {a, b})
      if (!mat.count(m))
        fail(where(sc, *s), "between", s->params.get_text("between"), "no [material." + m + "] section");
  }
  auto law = [&](const SceneSection& s) {
    contact::LinearParams c;
    c.deformability = s.params.get_text("form") == "deformability";
    c.emod = s.params.get_real("emod");
    c.kappa = s.params.get_real("kappa");
    c.kn = s.params.get_real("kn");
    c.ks = s.params.get_real("ks");
    c.mu = s.params.get_real("mu");
    c.gamma_n = s.params.get_real("gamma_n");
    const std::string w = where(sc, s);
    contact::part_id(contact::PartKind::Normal, s.params.get_text("normal"), w);
    contact::part_id(contact::PartKind::Tangential, s.params.get_text("tangential"), w);
    c.rolling = contact::part_id(contact::PartKind::Rolling, s.params.get_text("rolling"), w);
    c.mu_r = s.params.get_real("mu_r");
    if (c.rolling == 1 && !(c.mu_r > 0))
      fail(w, "mu_r", s.params.value_text("mu_r"), "rolling = elastic_plastic needs mu_r > 0");
    if (c.deformability && !(c.emod > 0))
      fail(where(sc, s), "emod", s.params.value_text("emod"), "must be positive for form = deformability");
    if (!c.deformability && !(c.kn > 0 && c.ks > 0))
      fail(where(sc, s), "kn", s.params.value_text("kn"), "kn and ks must be positive for form = direct");
    return c;
  };
  for (const auto* s : sc.of("contact")) {
    if (s == deflt)
      continue;
    std::istringstream in(s->params.get_text("between"));
    std::string a, b;
    in >> a >> b;
    e.table.set(mat[a], mat[b], law(*s));
    given[mat[a] * nm + mat[b]] = given[mat[b] * nm + mat[a]] = 1;
  }
  for (int a = 0; a < nm; ++a)
    for (int b = a; b < nm; ++b)
      if (!given[a * nm + b]) {
        if (!deflt)
          fail(sc.path, fmt::format("no [contact] section for materials '{}' and '{}' (add one, or "
                                    "[contact.default])", st.materials[a], st.materials[b]));
        e.table.set(a, b, law(*deflt));
      }

  apply_contact_effects(sc.effects, st, material_roles(sc, mat));

  for (const auto* s : sc.of("wall")) {
    Wall w;
    w.name = s->name;
    w.point = v4(s->params.get_vec3("point"));
    V4 n = v4(s->params.get_vec3("normal"));
    if (!(norm(n) > 0))
      fail(where(sc, *s), "normal", s->params.value_text("normal"), "must not be zero");
    w.normal = (1.0 / norm(n)) * n;
    V4 u = v4(s->params.get_vec3("u"));
    u = u - dot(u, w.normal) * w.normal;
    const double hu = s->params.get_real("half_u"), hv = s->params.get_real("half_v");
    if ((hu > 0 || hv > 0) && !(norm(u) > 1e-12))
      fail(where(sc, *s), "u", s->params.value_text("u"), "must not be parallel to the normal");
    if (norm(u) > 0) {
      w.u = (1.0 / norm(u)) * u;
      w.v = cross(w.normal, w.u);
    }
    w.half_u = hu > 0 ? hu : std::numeric_limits<double>::infinity();
    w.half_v = hv > 0 ? hv : std::numeric_limits<double>::infinity();
    w.velocity = v4(s->params.get_vec3("velocity"));
    w.material = material(*s);
    const double target = s->params.get_real("servo_stress");
    if (target > 0) {
      w.servo = true;
      w.servo_target = target;
      w.servo_area = s->params.get_real("servo_area") > 0 ? s->params.get_real("servo_area") : 4 * hu * hv;
      if (!(w.servo_area > 0))
        fail(where(sc, *s), "servo_area", s->params.value_text("servo_area"),
             "a servo on an infinite plane needs its area");
      w.servo_gain = s->params.get_real("servo_gain");
      w.servo_max_speed = s->params.get_real("servo_max_speed");
    }
    if (const double load = s->params.get_real("load"); load > 0) {
      if (w.servo)
        fail(where(sc, *s), "load", s->params.value_text("load"), "a wall is a dead weight or a servo, not both (servo_stress > 0)");
      make_dead_weight(w, load, s->params.get_real("mass"), st.density_scaling);
    }
    e.walls.push_back(w);
  }

  for (const auto* s : sc.of("membrane")) {
    MembraneSpec m;
    m.name = s->name;
    m.centre = v4(s->params.get_vec3("centre"));
    m.radius = s->params.get_real("radius");
    m.height = s->params.get_real("height");
    m.layers = static_cast<int>(s->params.get_int("layers"));
    m.segments = static_cast<int>(s->params.get_int("segments"));
    m.material = material(*s);
    m.pressure = s->params.get_real("pressure");
    m.gain = s->params.get_real("gain");
    m.max_speed = s->params.get_real("max_speed");
    add_membrane(e.walls, m);
  }

  for (const auto* s : sc.of("grid")) {
    GridRecord g;
    g.name = s->name;
    g.file = s->params.get_text("file");
    if (g.file.empty())
      fail(where(sc, *s), "file", "", "name the grid.h5 to load");
    g.spec = read_specimen(g.file);
    g.material = s->params.get_text("material");
    material(*s);
    const double scale = s->params.get_real("bond_emod_scale");
    for (auto& bp : g.spec.bond_params)
      bp.emod *= scale;
    apply_grid_effects(sc.effects, g);
    if (!sc.protocol.empty()) { // the protocol places it
      st.grids.push_back(std::move(g));
      continue;
    }
    GridPlacement gp;
    gp.offset = v4(s->params.get_vec3("offset"));
    g.offset = gp.offset;
    gp.material = material(*s);
    gp.bond_tau_v = g.bond_tau_v;
    gp.bond_prestrain = g.bond_prestrain;
    g.first_id = add_grid(e, g.spec, gp);
    const V4 cv = v4(s->params.get_vec3("clamp_velocity"));
    for (size_t k = 0; k < g.spec.spheres.size(); ++k)
      if (g.spec.spheres.tag[k].clamp) {
        V4& v = e.p.vel[e.p.index_of[g.first_id + static_cast<int>(k)]];
        v = {cv.x, cv.y, cv.z, v.w};
      }
    st.grids.push_back(std::move(g));
  }

  for (const auto* s : sc.of("clumps")) {
    const std::string file = s->params.get_text("file");
    if (file.empty())
      fail(where(sc, *s), "file", "", "name the clumps.h5 to load");
    const ClumpLibrary lib = read_clumps(file);
    const int m = material(*s);
    const long count = s->params.get_int("count");
    // Member spheres in the cell hash (as the specimen preparation does): clumps may interlock
    // in the initial state, so a box holds far more than their bounding spheres would allow.
    std::vector<double> bound;
    std::vector<std::vector<V4>> members(lib.templates.size());
    double rmax = 0;
    for (size_t ti = 0; ti < lib.templates.size(); ++ti) {
      bound.push_back(bounding_radius(lib.templates[ti]));
      for (const auto& q : lib.templates[ti].spheres) {
        members[ti].push_back({q[0], q[1], q[2], q[3]});
        rmax = std::max(rmax, q[3]);
      }
    }
    Placer pl(v4(s->params.get_vec3("region_lo")), v4(s->params.get_vec3("region_hi")), rmax,
              static_cast<std::uint64_t>(s->params.get_int("seed")));
    for (long k = 0; k < count; ++k) {
      const size_t ti = static_cast<size_t>(pl.rng()() % lib.templates.size());
      V4 c;
      std::array<double, 4> q;
      if (!pl.place_group(members[ti], bound[ti], c, q))
        fail(where(sc, *s), "count", std::to_string(count),
             fmt::format("only {} clumps fit in the box without overlap", k));
      add_clump(e.p, e.clumps, lib.templates[ti], density[m], {c.x, c.y, c.z, 0}, q, m);
    }
  }

  for (const auto* s : sc.of("spheres")) {
    const int m = material(*s);
    const std::string file = s->params.get_text("file");
    auto add = [&](const V4& c, double r) {
      if (!(r > 0) || !std::isfinite(c.x + c.y + c.z))
        fail(where(sc, *s), "sphere", fmt::format("{} {} {} {}", c.x, c.y, c.z, r),
             "radius must be positive and the centre finite");
      e.p.add(c, r, density[m] * 4.0 / 3.0 * kPi * r * r * r, m, -1);
    };
    if (!file.empty()) {
      std::ifstream in(file);
      if (!in)
        fail(where(sc, *s), "file", file, "cannot open");
      std::string line;
      while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
          continue;
        std::istringstream ls(line);
        double x, y, z, r;
        if (!(ls >> x >> y >> z >> r))
          fail(where(sc, *s), "file", file, "line '" + line + "' is not 'x y z r'");
        add({x, y, z, 0}, r);
      }
    } else {
      const double r = s->params.get_real("radius");
      Placer pl(v4(s->params.get_vec3("region_lo")), v4(s->params.get_vec3("region_hi")), r,
                static_cast<std::uint64_t>(s->params.get_int("seed")));
      const long count = s->params.get_int("count");
      for (long k = 0; k < count; ++k) {
        V4 c;
        if (!pl.place(r, c))
          fail(where(sc, *s), "count", std::to_string(count),
               fmt::format("only {} spheres fit in the box without overlap", k));
        add({c.x, c.y, c.z, 0}, r);
      }
    }
  }
  st.scale_inertia(0, 0);
  if (!sc.protocol.empty()) {
    find_protocol(sc.protocol, sc.path).build(st, sc);
    return st;
  }
  if (e.p.size() == 0)
    fail(sc.path, "the scene holds no spheres, clumps or grids");
  st.retime("run");
  Stage run_stage;
  run_stage.name = "run";
  run_stage.max_duration = st.duration;
  st.stages.push_back(run_stage);
  return st;
}

} // namespace interlock::solver
