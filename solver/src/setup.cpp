#include "interlock/solver/setup.hpp"

#include "interlock/solver/contact/registry.hpp"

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

// Rejection placement of bounding spheres in a box, with a cell hash against overlaps.
class Placer {
public:
  Placer(const V4& lo, const V4& hi, double rmax, std::uint64_t seed)
      : lo_(lo), hi_(hi), cell_(2 * rmax), rng_(seed) {}
  bool place(double r, V4& out, int tries = 2000) {
    std::uniform_real_distribution<double> ux(lo_.x + r, hi_.x - r), uy(lo_.y + r, hi_.y - r),
        uz(lo_.z + r, hi_.z - r);
    for (int t = 0; t < tries; ++t) {
      const V4 c{ux(rng_), uy(rng_), uz(rng_), r};
      if (free(c)) {
        cells_[key(c)].push_back(c);
        out = c;
        return true;
      }
    }
    return false;
  }
  std::mt19937_64& rng() { return rng_; }

private:
  long key(const V4& c) const { return key3(cx(c.x, lo_.x), cx(c.y, lo_.y), cx(c.z, lo_.z)); }
  long cx(double v, double l) const { return static_cast<long>(std::floor((v - l) / cell_)); }
  static long key3(long a, long b, long c) { return ((a + 1) << 42) | ((b + 1) << 21) | (c + 1); }
  bool free(const V4& c) const {
    const long a = cx(c.x, lo_.x), b = cx(c.y, lo_.y), d = cx(c.z, lo_.z);
    for (long i = a - 1; i <= a + 1; ++i)
      for (long j = b - 1; j <= b + 1; ++j)
        for (long k = d - 1; k <= d + 1; ++k) {
          auto it = cells_.find(key3(i, j, k));
          if (it == cells_.end())
            continue;
          for (const auto& o : it->second) {
            const V4 dd = o - c;
            if (dot(dd, dd) < (o.w + c.w) * (o.w + c.w))
              return false;
          }
        }
    return true;
  }
  V4 lo_, hi_;
  double cell_;
  std::mt19937_64 rng_;
  std::unordered_map<long, std::vector<V4>> cells_;
};

} // namespace

Setup build_setup(const Scene& sc) {
  Setup st;
  Engine& e = st.engine;
  const ParamSet& run = sc.run;
  st.duration = run.get_real("duration");
  st.frame_dt = run.get_real("frame_interval");
  st.series_dt = run.get_real("series_interval");
  st.checkpoint_dt = run.get_real("checkpoint_interval");
  e.gravity = v4(run.get_vec3("gravity"));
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
    e.walls.push_back(w);
  }

  for (const auto* s : sc.of("membrane")) {
    // Rectangles on the faces of a regular prism around the cylinder (tangent at its radius): each
    // moves along its inward normal only (radially) under its own servo.
    const V4 c = v4(s->params.get_vec3("centre"));
    const double R = s->params.get_real("radius"), H = s->params.get_real("height");
    const int nl = static_cast<int>(s->params.get_int("layers")), ns = static_cast<int>(s->params.get_int("segments"));
    const double half_w = R * std::tan(kPi / ns), half_h = H / (2 * nl);
    for (int l = 0; l < nl; ++l)
      for (int k = 0; k < ns; ++k) {
        const double th = 2 * kPi * (k + 0.5) / ns;
        Wall w;
        w.name = fmt::format("{}.{}.{}", s->name, l, k);
        w.normal = {-std::cos(th), -std::sin(th), 0, 0};
        w.point = {c.x + R * std::cos(th), c.y + R * std::sin(th), c.z + (2 * l + 1) * half_h, 0};
        w.u = {-std::sin(th), std::cos(th), 0, 0};
        w.v = cross(w.normal, w.u);
        w.half_u = half_w;
        w.half_v = half_h;
        w.material = material(*s);
        w.servo = true;
        w.servo_target = s->params.get_real("pressure");
        w.servo_area = 4 * half_w * half_h;
        w.servo_gain = s->params.get_real("gain");
        w.servo_max_speed = s->params.get_real("max_speed");
        e.walls.push_back(w);
      }
  }

  for (const auto* s : sc.of("grid")) {
    GridRecord g;
    g.name = s->name;
    g.file = s->params.get_text("file");
    if (g.file.empty())
      fail(where(sc, *s), "file", "", "name the grid.h5 to load");
    g.spec = read_specimen(g.file);
    GridPlacement gp;
    gp.offset = v4(s->params.get_vec3("offset"));
    gp.material = material(*s);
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
    std::vector<double> bound;
    double rmax = 0;
    for (const auto& t : lib.templates) {
      double b = 0;
      for (const auto& q : t.spheres)
        b = std::max(b, std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) + q[3]);
      bound.push_back(b);
      rmax = std::max(rmax, b);
    }
    Placer pl(v4(s->params.get_vec3("region_lo")), v4(s->params.get_vec3("region_hi")), rmax,
              static_cast<std::uint64_t>(s->params.get_int("seed")));
    std::normal_distribution<double> gq(0, 1);
    for (long k = 0; k < count; ++k) {
      const size_t ti = static_cast<size_t>(pl.rng()() % lib.templates.size());
      V4 c;
      if (!pl.place(bound[ti], c))
        fail(where(sc, *s), "count", std::to_string(count),
             fmt::format("only {} clumps fit in the box without overlap", k));
      std::array<double, 4> q{gq(pl.rng()), gq(pl.rng()), gq(pl.rng()), gq(pl.rng())};
      const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      for (double& x : q)
        x /= n;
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
  if (e.p.size() == 0)
    fail(sc.path, "the scene holds no spheres, clumps or grids");
  // Density scaling: inertia only (masses and moments), so quasi-static runs take larger steps.
  st.density_scaling = run.get_real("density_scaling");
  if (st.density_scaling != 1) {
    const double f = st.density_scaling;
    for (size_t i = 0; i < e.p.size(); ++i) {
      e.p.vel[i].w /= f;
      e.p.omega[i].w /= f;
      e.p.inv_mass_c[i] /= f;
    }
    for (auto& c : e.clumps) {
      c.mass *= f;
      c.inertia = f * c.inertia;
    }
  }
  e.rebuild();
  e.dt = run.get_real("dt") > 0 ? run.get_real("dt") : e.critical_dt(run.get_real("dt_safety"));
  return st;
}

} // namespace interlock::solver
