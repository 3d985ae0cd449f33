#include "interlock/core/atomic_file.hpp"
#include "interlock/core/clumps.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/h5.hpp"
#include "interlock/core/specimen_io.hpp"

#include <cmath>

namespace interlock {
namespace {

struct NumAttr {
  const char* name;
  double Fidelity::*field;
};
constexpr NumAttr kFidelity[] = {
    {"mesh_volume", &Fidelity::mesh_volume},   {"clump_volume", &Fidelity::clump_volume},
    {"ev", &Fidelity::ev},                     {"outside", &Fidelity::outside},
    {"uncovered", &Fidelity::uncovered},       {"symdiff", &Fidelity::symdiff},
    {"max_protrusion", &Fidelity::max_protrusion},
    {"error_estimate", &Fidelity::error_estimate},
};

std::vector<double> flat(const Vec3& v) { return {v[0], v[1], v[2]}; }

} // namespace

void write_clumps(const std::string& path, const ClumpLibrary& lib) {
  AtomicPath out(path);
  {
    H5File f = H5File::create(out.tmp());
    write_provenance(f, "interlock.clumps", lib.provenance);
    f.group("/templates");
    std::string names;
    for (const auto& t : lib.templates) {
      names += (names.empty() ? "" : "\n") + t.name;
      const std::string g = "/templates/" + t.name;
      std::vector<double> s;
      for (const auto& q : t.spheres)
        s.insert(s.end(), q.begin(), q.end());
      f.write(g + "/spheres", s, 4);
      f.write(g + "/centroid", flat(t.centroid));
      f.write(g + "/principal_moments", flat(t.principal_moments));
      std::vector<double> ax;
      for (const auto& a : t.principal_axes)
        ax.insert(ax.end(), a.begin(), a.end());
      f.write(g + "/principal_axes", ax, 3);
      f.attr(g, "volume", t.volume);
      for (const auto& a : kFidelity)
        f.attr(g, a.name, t.fidelity.*(a.field));
      f.attr(g, "method", t.method);
      f.attr(g, "source", t.source);
      f.attr(g, "source_hash", t.source_hash);
      f.attr(g, "mesh_report", t.mesh_report);
      f.attr(g, "units", "spheres m (x y z r, principal frame); volume m3; "
                         "principal_moments m5 per unit density (I/rho)");
    }
    f.attr("/templates", "names", names);
  }
  out.commit();
}

ClumpLibrary read_clumps(const std::string& path) {
  const H5File f = H5File::open(path);
  ClumpLibrary lib;
  lib.provenance = read_provenance(f, "interlock.clumps");
  const std::string names = f.attr_text("/templates", "names");
  size_t pos = 0;
  while (pos < names.size()) {
    const size_t nl = names.find('\n', pos);
    const std::string name = names.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? names.size() : nl + 1;
    ClumpTemplate t;
    t.name = name;
    const std::string g = "/templates/" + name;
    size_t cols = 0;
    const auto s = f.read_f64(g + "/spheres", &cols);
    if (cols != 4 || s.empty())
      fail(path, g + "/spheres must be a non-empty n x 4 table");
    for (size_t i = 0; i < s.size(); i += 4) {
      if (!(s[i + 3] > 0) || !std::isfinite(s[i]) || !std::isfinite(s[i + 1]) ||
          !std::isfinite(s[i + 2]))
        fail(path, g + "/spheres row " + std::to_string(i / 4), std::to_string(s[i + 3]),
             "radius must be positive and the centre finite");
      t.spheres.push_back({s[i], s[i + 1], s[i + 2], s[i + 3]});
    }
    const auto c = f.read_f64(g + "/centroid");
    const auto m = f.read_f64(g + "/principal_moments");
    const auto ax = f.read_f64(g + "/principal_axes");
    if (c.size() != 3 || m.size() != 3 || ax.size() != 9)
      fail(path, g + ": centroid, principal_moments or principal_axes has the wrong size");
    t.centroid = {c[0], c[1], c[2]};
    t.principal_moments = {m[0], m[1], m[2]};
    for (int k = 0; k < 3; ++k)
      t.principal_axes[k] = {ax[3 * k], ax[3 * k + 1], ax[3 * k + 2]};
    t.volume = f.attr_number(g, "volume");
    if (!(t.volume > 0))
      fail(path, g + "@volume", std::to_string(t.volume), "must be positive");
    for (const auto& a : kFidelity)
      t.fidelity.*(a.field) = f.attr_number(g, a.name);
    t.method = f.attr_text(g, "method");
    t.source = f.attr_text(g, "source");
    t.source_hash = f.attr_text(g, "source_hash");
    t.mesh_report = f.attr_text(g, "mesh_report");
    lib.templates.push_back(std::move(t));
  }
  return lib;
}

} // namespace interlock
