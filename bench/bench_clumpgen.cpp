// Benchmark (not a test): clumpgen on the shared scans (skipped when ../shared/data/meshes is
// absent) and on synth particles, for E_V targets 0.15, 0.087, 0.05, 0.02, with fm and the
// greedy default: spheres, achieved E_V, symmetric difference, time. Then the sphere-count
// ratio at 0.087, a ~10,000-face mesh (target < 1 s) and a ~1,000,000-face mesh (< 60 s,
// peak memory printed), each timed from the file to the template.
#include "interlock/clumpgen/build.hpp"
#include "interlock/clumpgen/synth.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/resource.h>

using namespace interlock;
using namespace interlock::clumpgen;
namespace fs = std::filesystem;

namespace {

double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

std::string find_shared() {
  for (const char* up : {"../shared/data/meshes", "../../shared/data/meshes", "../../../shared/data/meshes"})
    if (fs::is_directory(up))
      return up;
  return "";
}

} // namespace

int main() {
  const fs::path tmp = fs::temp_directory_path() / "interlock_bench_clumpgen";
  fs::create_directories(tmp);
  std::vector<std::string> meshes;
  const std::string shared = find_shared();
  if (shared.empty())
    std::printf("bench_clumpgen: ../shared/data/meshes absent: scans skipped, synth only\n");
  else
    for (const char* n : {"SP1A.stl", "SP2A.stl", "SP3A.stl"})
      meshes.push_back((fs::path(shared) / n).string());
  for (int s = 1; s <= 3; ++s) {
    SynthOptions o;
    o.seed = static_cast<std::uint64_t>(s);
    const auto p = (tmp / ("synth_" + std::to_string(s) + ".stl")).string();
    write_stl(p, synth_particle(o));
    meshes.push_back(p);
  }
  std::printf("| mesh | faces | E_V target | fm spheres | fm E_V | fm symdiff | fm s | greedy spheres | "
              "greedy E_V | greedy symdiff | greedy s | fm/greedy |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  bool ratio_met = true;
  for (const auto& m : meshes) {
    for (double ev : {0.15, 0.087, 0.05, 0.02}) {
      Built r[2];
      bool ok[2] = {false, false};
      std::string fail_msg[2];
      int k = 0;
      for (const char* method : {"fm", "greedy"}) {
        BuildOptions o;
        o.clump.ev_target = ev;
        o.clump.method = method;
        o.clump.max_spheres = 20000;
        o.repair = true; // SP1A has a hole
        try {
          r[k] = build_template(m, o);
          ok[k] = true;
        } catch (const std::exception& e) {
          const std::string w = e.what();
          const auto at = w.find("not reached: ");
          fail_msg[k] = at == std::string::npos ? w : w.substr(at + 13, w.find(" (", at) - at - 13);
        }
        ++k;
      }
      auto cell = [&](int i) {
        char b[160];
        if (!ok[i])
          return "not reached: " + fail_msg[i] + " | | |";
        std::snprintf(b, sizeof b, "%zu | %.4f | %.4f | %.2f", r[i].tmpl.spheres.size(),
                      r[i].tmpl.fidelity.ev, r[i].tmpl.fidelity.symdiff / r[i].tmpl.volume,
                      r[i].seconds);
        return std::string(b);
      };
      const double ratio = ok[0] && ok[1] ? static_cast<double>(r[0].tmpl.spheres.size()) /
                                                r[1].tmpl.spheres.size()
                                          : 0;
      if (ev == 0.087 && ratio < 1.5)
        ratio_met = false;
      std::printf("| %s | %zu | %.3f | %s | %s | %.2f |\n", template_name(m).c_str(),
                  ok[1] ? r[1].report.faces : r[0].report.faces, ev, cell(0).c_str(),
                  cell(1).c_str(), ratio);
    }
  }
  std::printf("bench_clumpgen: fm/greedy >= 1.5 at E_V 0.087 on every mesh: %s\n",
              ratio_met ? "met" : "MISSED");

  // Large meshes, shape kept by midpoint subdivision: SP3A x1 (10,112 faces) and SP2A x5
  // (1,159,168 faces), or synth particles of about those sizes when the scans are absent.
  auto large = [&](Mesh m, const std::string& name, size_t faces, double limit) {
    int level = 0;
    while (m.f.size() < faces) {
      m = subdivide(m);
      ++level;
    }
    const auto p = (tmp / (name + "_large.stl")).string();
    write_stl_binary(p, m);
    const size_t nf = m.f.size();
    m = Mesh{};
    BuildOptions o;
    const auto t0 = std::chrono::steady_clock::now();
    const Built b = build_template(p, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("bench_clumpgen: %s subdivided x%d: %zu faces, E_V 0.087: %zu spheres, E_V %.4f, "
                "%.2f s from the file (target < %g s: %s), peak memory so far %.0f MB\n",
                name.c_str(), level, nf, b.tmpl.spheres.size(), b.tmpl.fidelity.ev, s, limit,
                s < limit ? "met" : "MISSED", peak_mb());
  };
  auto base = [&](const char* scan, int vertices) {
    if (!shared.empty())
      return clean_mesh(load_mesh((fs::path(shared) / scan).string()), false, scan, nullptr);
    SynthOptions o;
    o.vertices = vertices;
    return synth_particle(o);
  };
  large(base("SP3A.stl", 80), shared.empty() ? "synth80" : "SP3A", 10000, 1.0);
  large(base("SP2A.stl", 40), shared.empty() ? "synth40" : "SP2A", 1000000, 60.0);
  fs::remove_all(tmp);
  return 0;
}
