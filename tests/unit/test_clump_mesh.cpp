#include "interlock/clumpgen/synth.hpp"
#include "interlock/core/error.hpp"
#include "mesh_helpers.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace interlock;
using namespace interlock::clumpgen;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& n) {
  const fs::path d = fs::temp_directory_path() / ("interlock_mesh_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / n;
}
} // namespace

TEST_CASE("mass properties: unit cube", "[clumpgen][mass]") {
  const auto p = mass_properties(box(1, 1, 1), "cube");
  CHECK(p.volume == Approx(1.0));
  for (int k = 0; k < 3; ++k) {
    CHECK(p.centroid[k] == Approx(0.5));
    CHECK(p.inertia[k][k] == Approx(1.0 / 6));
    CHECK(p.principal_moments[k] == Approx(1.0 / 6));
  }
  CHECK(p.inertia[0][1] == Approx(0.0).margin(1e-14));
}

TEST_CASE("mass properties: right tetrahedron against the closed form", "[clumpgen][mass]") {
  Mesh t;
  t.v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  t.f = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const auto p = mass_properties(t, "tet");
  CHECK(p.volume == Approx(1.0 / 6));
  for (int k = 0; k < 3; ++k)
    CHECK(p.centroid[k] == Approx(0.25));
  // About the centroid: int x^2 = 1/160, int xy = -1/480 -> Ixx = 1/80, Ixy = +1/480.
  CHECK(p.inertia[0][0] == Approx(1.0 / 80));
  CHECK(p.inertia[0][1] == Approx(1.0 / 480));
}

TEST_CASE("mass properties are invariant under rotation and shift", "[clumpgen][mass]") {
  Mesh m = box(3, 2, 1);
  const double ux = 1 / std::sqrt(3.0);
  rotate_shift(m, {ux, ux, ux}, 0.7, {5, -2, 1});
  const auto p = mass_properties(m, "box");
  CHECK(p.volume == Approx(6));
  const double V = 6;
  // Ascending principal moments: (4+1)/12 V, (9+1)/12 V, (9+4)/12 V.
  CHECK(p.principal_moments[0] == Approx(V * 5 / 12));
  CHECK(p.principal_moments[1] == Approx(V * 10 / 12));
  CHECK(p.principal_moments[2] == Approx(V * 13 / 12));
  Mesh c = box(3, 2, 1);
  rotate_shift(c, {ux, ux, ux}, 0.7, {0, 0, 0});
  const auto q = mass_properties(c, "box");
  CHECK(p.centroid[0] - q.centroid[0] == Approx(5));
  CHECK(p.centroid[1] - q.centroid[1] == Approx(-2));
  // Principal axes are orthonormal and right-handed.
  const auto& a = p.principal_axes;
  const Vec3 cr{a[0][1] * a[1][2] - a[0][2] * a[1][1], a[0][2] * a[1][0] - a[0][0] * a[1][2],
                a[0][0] * a[1][1] - a[0][1] * a[1][0]};
  for (int k = 0; k < 3; ++k)
    CHECK(cr[k] == Approx(a[2][k]).margin(1e-12));
}

TEST_CASE("mass properties of a tessellated ellipsoid converge to the analytic values",
          "[clumpgen][mass]") {
  const double a = 3, b = 2, c = 1;
  double prev_err = 1;
  for (int level : {2, 3, 4, 5}) {
    Mesh m = icosphere(1, level);
    for (auto& p : m.v) {
      p[0] *= a;
      p[1] *= b;
      p[2] *= c;
    }
    const auto mp = mass_properties(m, "ellipsoid");
    const double V = 4.0 / 3.0 * M_PI * a * b * c;
    const double err = std::abs(mp.volume - V) / V;
    CHECK(err < prev_err / 3); // second-order convergence: about 4x per level
    prev_err = err;
    if (level == 5) {
      CHECK(err < 2e-3);
      CHECK(mp.inertia[0][0] == Approx(V * (b * b + c * c) / 5).epsilon(5e-3));
      CHECK(mp.inertia[2][2] == Approx(V * (a * a + b * b) / 5).epsilon(5e-3));
    }
  }
}

TEST_CASE("mesh cleaning welds, reorients, and refuses or repairs holes", "[clumpgen][mesh]") {
  // STL-style: three vertices per face, one face wound the wrong way.
  Mesh soup;
  const Mesh cube = box(1, 1, 1);
  for (size_t k = 0; k < cube.f.size(); ++k) {
    const int b = static_cast<int>(soup.v.size());
    for (int j : cube.f[k])
      soup.v.push_back(cube.v[j]);
    soup.f.push_back(k == 3 ? std::array<int, 3>{b, b + 2, b + 1} : std::array<int, 3>{b, b + 1, b + 2});
  }
  MeshReport r;
  const Mesh m = clean_mesh(soup, false, "soup", &r);
  CHECK(r.vertices_read == 36);
  CHECK(r.vertices == 8);
  CHECK(r.welded == 28);
  CHECK(r.reoriented == 1);
  CHECK(mass_properties(m, "soup").volume == Approx(1));
  // Inward-facing everywhere: flipped outward.
  Mesh inward = box(1, 1, 1);
  for (auto& f : inward.f)
    std::swap(f[1], f[2]);
  CHECK(mass_properties(clean_mesh(inward, false, "inward", &r), "x").volume == Approx(1));
  // A hole: refused unless --repair, which closes it.
  Mesh open = box(1, 1, 1);
  open.f.pop_back();
  CHECK_THROWS_WITH(clean_mesh(open, false, "open.stl", &r),
                    Contains("open.stl") && Contains("boundary edges") && Contains("--repair"));
  const Mesh fixed = clean_mesh(open, true, "open.stl", &r);
  CHECK(r.holes_filled == 1);
  CHECK(mass_properties(fixed, "x").volume == Approx(1));
}

TEST_CASE("non-manifold and self-intersecting meshes are refused", "[clumpgen][mesh]") {
  Mesh two = box(1, 1, 1);
  Mesh other = box(1, 1, 1);
  rotate_shift(other, {0, 0, 1}, 0.3, {0.5, 0.2, 0.1});
  const int n = static_cast<int>(two.v.size());
  for (auto& p : other.v)
    two.v.push_back(p);
  for (auto f : other.f)
    two.f.push_back({f[0] + n, f[1] + n, f[2] + n});
  CHECK_THROWS_WITH(clean_mesh(two, false, "two.stl", nullptr), Contains("self-intersecting"));
  // Three faces on one edge.
  Mesh fin = box(1, 1, 1);
  fin.v.push_back({0.5, -1, 0.5});
  fin.f.push_back({0, 1, 8});
  CHECK_THROWS_WITH(clean_mesh(fin, false, "fin.stl", nullptr), Contains("non-manifold"));
}

TEST_CASE("meshes load from ASCII and binary STL, OBJ and PLY, bad files are named",
          "[clumpgen][mesh][io]") {
  const Mesh cube = box(2, 1, 1);
  const auto stl = scratch("cube.stl").string();
  write_stl(stl, cube);
  CHECK(mass_properties(clean_mesh(load_mesh(stl), false, stl, nullptr), stl).volume == Approx(2));
  // Binary STL.
  const auto bin = scratch("cube_bin.stl").string();
  write_stl_binary(bin, cube);
  CHECK(mass_properties(clean_mesh(load_mesh(bin), false, bin, nullptr), bin).volume == Approx(2));
  const auto obj = scratch("cube.obj").string();
  {
    std::ofstream f(obj);
    for (const auto& p : cube.v)
      f << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (const auto& t : cube.f)
      f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  CHECK(mass_properties(clean_mesh(load_mesh(obj), false, obj, nullptr), obj).volume == Approx(2));
  const auto ply = scratch("cube.ply").string();
  {
    std::ofstream f(ply);
    f << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
         "property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& p : cube.v)
      f << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (const auto& t : cube.f)
      f << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  CHECK(mass_properties(clean_mesh(load_mesh(ply), false, ply, nullptr), ply).volume == Approx(2));
  CHECK_THROWS_WITH(load_mesh("/nonexistent/scan.stl"), Contains("/nonexistent/scan.stl") && Contains("no such file"));
  const auto xyz = scratch("scan.xyz").string();
  std::ofstream(xyz) << "1 2 3\n";
  CHECK_THROWS_WITH(load_mesh(xyz), Contains("unknown mesh format"));
  const auto empty = scratch("empty.stl").string();
  std::ofstream(empty) << "solid empty\nendsolid empty\n";
  CHECK_THROWS_WITH(load_mesh(empty), Contains("empty.stl"));
}

TEST_CASE("the shared SP1A scan has a hole: refused, then repaired", "[clumpgen][mesh][shared]") {
  const std::string p = "../shared/data/meshes/SP1A.stl";
  std::string path;
  for (const char* up : {"", "../", "../../", "../../../"})
    if (fs::exists(std::string(up) + p))
      path = std::string(up) + p;
  if (path.empty()) {
    WARN("../shared/data/meshes absent: skipped");
    return;
  }
  MeshReport r;
  CHECK_THROWS_WITH(clean_mesh(load_mesh(path), false, path, &r), Contains("boundary edges = '3'"));
  const Mesh m = clean_mesh(load_mesh(path), true, path, &r);
  CHECK(r.holes_filled == 1);
  CHECK(mass_properties(m, path).volume > 0);
}
