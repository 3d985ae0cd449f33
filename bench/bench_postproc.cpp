// Benchmark (not a test): `roses` on a frame with 10^6 contacts (target < 2 s), timed as the
// library call (select + fit) and as the whole command (read run.h5, fit, CSV, PNG).
#include "interlock/postproc/roses.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

using namespace interlock;
using namespace interlock::postproc;

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 1000000;
  Frame f;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  const long spheres = n / 3;
  for (long i = 0; i < spheres; ++i) {
    f.pos.push_back({g(rng), g(rng), g(rng)});
    f.radius.push_back(0.005);
    f.flags.push_back(0);
  }
  for (long c = 0; c < n; ++c) {
    Vec3 v{g(rng), g(rng), 1.3 * g(rng)};
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    f.cids.push_back({static_cast<std::int32_t>(c % spheres), static_cast<std::int32_t>((c * 7 + 1) % spheres)});
    f.ckind.push_back(0);
    f.cnormal.push_back({v[0] / l, v[1] / l, v[2] / l});
    f.cfn.push_back(1 + std::abs(v[2] / l));
    f.cfs.push_back({0, 0, 0});
    f.cpoint.push_back({0, 0, 0});
  }
  f.wpoint = {{0, 0, 0}};
  f.wforce = {{0, 0, 0}};
  const auto t0 = std::chrono::steady_clock::now();
  const RoseFit r = fit_roses(select_contacts(f, "all", -1e300, 1e300), "xz", 10);
  const double lib = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto dir = std::filesystem::temp_directory_path() / "interlock_bench_postproc";
  std::filesystem::create_directories(dir);
  const std::string run = (dir / "run.h5").string();
  Series s;
  s.names = {"time [s]"};
  s.values = {0};
  write_run_file(run, {f}, s, {}, {"agg"});
  const std::string exe = (std::filesystem::path(argv[0]).parent_path() / "../postproc/postproc").string();
  const auto t1 = std::chrono::steady_clock::now();
  const int rc = std::system((exe + " roses " + run + " -q -o " + dir.string()).c_str());
  const double cmd = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf("bench_postproc: roses on %ld contacts: library %.3f s, whole command (read, fit, CSV, "
              "PNG) %.3f s (rc %d); target < 2 s: %s; a_c = %.4f\n",
              n, lib, cmd, rc, cmd < 2 ? "met" : "MISSED", r.ac);
  std::filesystem::remove_all(dir);
  return 0;
}
