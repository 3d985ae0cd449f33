#include "interlock/clumpgen/export.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/plot.hpp"
#include "interlock/core/vtk_writer.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <unistd.h>

namespace interlock::clumpgen {
namespace {
constexpr double kPi = 3.14159265358979323846;

template <class F> void write_text(const std::string& path, F&& body) {
  AtomicPath out(path);
  {
    std::ofstream f(out.tmp());
    body(f);
    if (!f)
      fail(path, "write failed");
  }
  out.commit();
}
} // namespace

Mesh to_principal_frame(const Mesh& m, const ClumpTemplate& t) {
  Mesh out = m;
  for (auto& p : out.v) {
    const Vec3 d{p[0] - t.centroid[0], p[1] - t.centroid[1], p[2] - t.centroid[2]};
    for (int k = 0; k < 3; ++k)
      p[k] = t.principal_axes[k][0] * d[0] + t.principal_axes[k][1] * d[1] + t.principal_axes[k][2] * d[2];
  }
  return out;
}

void write_lammps_molecule(const std::string& path, const ClumpTemplate& t, double density) {
  write_text(path, [&](std::ofstream& f) {
    const double mass = density * t.volume;
    double msum = 0;
    for (const auto& s : t.spheres)
      msum += 4.0 / 3.0 * kPi * s[3] * s[3] * s[3];
    f << fmt::format("# interlock clumpgen: {} ({} spheres, E_V {:.4f}); mass and inertia of "
                     "the polyhedron at density {:g} kg/m3; principal frame, SI\n\n",
                     t.name, t.spheres.size(), t.fidelity.ev, density);
    f << fmt::format("{} atoms\n", t.spheres.size());
    f << fmt::format("{:.10g} mass\n", mass);
    f << "0 0 0 com\n";
    f << fmt::format("{:.10g} {:.10g} {:.10g} 0 0 0 inertia\n\n", density * t.principal_moments[0],
                     density * t.principal_moments[1], density * t.principal_moments[2]);
    f << "Coords\n\n";
    for (size_t i = 0; i < t.spheres.size(); ++i)
      f << fmt::format("{} {:.10g} {:.10g} {:.10g}\n", i + 1, t.spheres[i][0], t.spheres[i][1],
                       t.spheres[i][2]);
    f << "\nTypes\n\n";
    for (size_t i = 0; i < t.spheres.size(); ++i)
      f << fmt::format("{} 1\n", i + 1);
    f << "\nDiameters\n\n";
    for (size_t i = 0; i < t.spheres.size(); ++i)
      f << fmt::format("{} {:.10g}\n", i + 1, 2 * t.spheres[i][3]);
    // Per-sphere masses share the polyhedron's mass in proportion to sphere volume.
    f << "\nMasses\n\n";
    for (size_t i = 0; i < t.spheres.size(); ++i)
      f << fmt::format("{} {:.10g}\n", i + 1,
                       mass * (4.0 / 3.0 * kPi * std::pow(t.spheres[i][3], 3)) / msum);
  });
}

void write_xyzr(const std::string& path, const ClumpTemplate& t) {
  write_text(path, [&](std::ofstream& f) {
    f << "# x y z r [m], principal frame of " << t.name << "\n";
    for (const auto& s : t.spheres)
      f << fmt::format("{:.10g} {:.10g} {:.10g} {:.10g}\n", s[0], s[1], s[2], s[3]);
  });
}

void write_clump_vtp(const std::string& path, const ClumpTemplate& t, const Mesh& m) {
  PolyData d;
  d.points = m.v;
  PointField radius{"radius", std::vector<double>(m.v.size(), 0.0), 1};
  PointField is_sphere{"is_sphere", std::vector<double>(m.v.size(), 0.0), 1};
  for (const auto& s : t.spheres) {
    d.points.push_back({s[0], s[1], s[2]});
    radius.values.push_back(s[3]);
    is_sphere.values.push_back(1);
  }
  d.point_fields = {radius, is_sphere};
  for (const auto& f : m.f)
    d.triangles.push_back({f[0], f[1], f[2]});
  write_vtp(path, d);
}

void render_clump_png(const std::string& path, const ClumpTemplate& t, const Mesh& m) {
  const std::string tri = path + ".tmp" + std::to_string(::getpid()) + ".tri";
  const std::string sph = path + ".tmp" + std::to_string(::getpid()) + ".sph";
  double ext = 0;
  {
    std::ofstream a(tri), b(sph);
    // Each view gets its own block: columns are the three projections (x-y, x-z, y-z).
    for (const auto& f : m.f) {
      for (int k : {0, 1, 2, 0})
        a << fmt::format("{:.6g} {:.6g} {:.6g}\n", m.v[f[k]][0] * 1e3, m.v[f[k]][1] * 1e3,
                         m.v[f[k]][2] * 1e3);
      a << "\n";
    }
    for (const auto& p : m.v)
      for (double x : p)
        ext = std::max(ext, std::abs(x) * 1e3);
    for (const auto& s : t.spheres)
      b << fmt::format("{:.6g} {:.6g} {:.6g} {:.6g}\n", s[0] * 1e3, s[1] * 1e3, s[2] * 1e3, s[3] * 1e3);
  }
  ext *= 1.1;
  std::string script = fmt::format(
      R"(set terminal pngcairo size 1500,560 font "sans,11"
set output '@OUT@'
set multiplot layout 1,3 title "{name}: {n} spheres, E_V = {ev:.4f}, symmetric difference {sd:.4f} V_S (mesh outline grey, spheres blue), mm, principal frame"
set size ratio -1
set style fill transparent solid 0.12 border lc rgb '#1f4e79'
set xrange [-{e}:{e}]
set yrange [-{e}:{e}]
)",
      fmt::arg("name", t.name), fmt::arg("n", t.spheres.size()), fmt::arg("ev", t.fidelity.ev),
      fmt::arg("sd", t.fidelity.symdiff / t.fidelity.mesh_volume), fmt::arg("e", ext));
  const char* views[3][3] = {{"1", "2", "x-y (long-intermediate)"},
                             {"1", "3", "x-z (long-short)"},
                             {"2", "3", "y-z (intermediate-short)"}};
  for (const auto& v : views)
    script += fmt::format("set title '{}'\nplot '{}' using {}:{} with lines lc rgb '#999999' "
                          "notitle, '{}' using {}:{}:4 with circles lc rgb '#1f77b4' notitle\n",
                          v[2], tri, v[0], v[1], sph, v[0], v[1]);
  script += "unset multiplot\n";
  try {
    render_gnuplot(script, path);
  } catch (...) {
    std::remove(tri.c_str());
    std::remove(sph.c_str());
    throw;
  }
  std::remove(tri.c_str());
  std::remove(sph.c_str());
}

} // namespace interlock::clumpgen
