#include "interlock/clumpgen/build.hpp"

#include "interlock/clumpgen/export.hpp"
#include "interlock/clumpgen/mesh_query.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>

namespace interlock::clumpgen {

std::string template_name(const std::string& path) {
  std::string s = std::filesystem::path(path).stem().string();
  for (char& c : s)
    if (c == '/' || c == ' ' || c == '.')
      c = '_';
  return s.empty() ? "particle" : s;
}

Built build_template(const std::string& path, const BuildOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Built b;
  Mesh m = clean_mesh(load_mesh(path), o.repair, path, &b.report);
  transform(m, o.scale, {0, 0, 0});
  MassProperties mp = mass_properties(m, path);
  if (o.size > 0) {
    const double deq = std::cbrt(6 * mp.volume / 3.14159265358979323846);
    transform(m, o.size / deq, {0, 0, 0});
    mp = mass_properties(m, path);
  }
  const MeshQuery q(m);
  const ClumpResult r = make_clump(m, q, mp.volume, o.clump, path);
  ClumpTemplate& t = b.tmpl;
  t.name = template_name(path);
  t.volume = mp.volume;
  t.centroid = mp.centroid;
  t.principal_moments = mp.principal_moments;
  t.principal_axes = mp.principal_axes;
  t.fidelity = r.fidelity;
  t.method = o.clump.method;
  t.source = path;
  t.source_hash = file_hash(path);
  t.mesh_report = b.report.text();
  Mesh centres;
  for (const auto& s : r.spheres)
    centres.v.push_back({s[0], s[1], s[2]});
  centres = to_principal_frame(centres, t);
  for (size_t i = 0; i < r.spheres.size(); ++i)
    t.spheres.push_back({centres.v[i][0], centres.v[i][1], centres.v[i][2], r.spheres[i][3]});
  b.mesh_principal = to_principal_frame(m, t);
  b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

} // namespace interlock::clumpgen
