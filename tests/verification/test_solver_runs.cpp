// The solver from its command line: scene validation (one line, non-zero exit, no run.h5), the
// servo holding a target stress on a packing, a killed run resumed bit for bit, determinism.
#include "../unit/cli_helpers.hpp"
#include "run_helpers.hpp"
#include "interlock/core/h5.hpp"
#include "interlock/core/run_io.hpp"
#include "interlock/core/specimen_io.hpp"
#include "interlock/gridgen/generate.hpp"
#include "interlock/solver/thread_share.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <omp.h>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

Run solver(const std::string& args) { return run_tool(SOLVER_EXE, args); }

const char* kBox = R"(
[run]
duration = "DURATION"
local_damping = 0.7
frame_interval = "0.05 s"
series_interval = "1 ms"
checkpoint_interval = "0.05 s"
threads = THREADS

[material.agg]
density = 2650

[material.wall]
density = 7800

[contact.default]
emod = "20 MPa"
kappa = 1.5
mu = 0.5

[spheres.bed]
count = 200
radius = "2.5 mm"
region_lo = [0, 0, 0]
region_hi = [0.05, 0.05, 0.1]
seed = 7

[wall.floor]
material = "wall"
[wall.x0]
normal = [1, 0, 0]
material = "wall"
[wall.x1]
point = [0.05, 0, 0]
normal = [-1, 0, 0]
material = "wall"
[wall.y0]
normal = [0, 1, 0]
material = "wall"
[wall.y1]
point = [0, 0.05, 0]
normal = [0, -1, 0]
material = "wall"
[wall.top]
point = [0.025, 0.025, 0.1]
normal = [0, 0, -1]
half_u = "25 mm"
half_v = "25 mm"
material = "wall"
servo_stress = "10 kPa"
servo_gain = 2e-5
servo_max_speed = 0.2
)";

std::string scene(const std::string& name, const std::string& duration, int threads,
                  const std::string& extra = "", const std::string& box = kBox) {
  std::string s = box;
  s.replace(s.find("DURATION"), 8, duration);
  s.replace(s.find("THREADS"), 7, std::to_string(threads));
  const auto p = cli_dir() / name;
  std::ofstream(p) << s << extra;
  return p.string();
}

} // namespace

TEST_CASE("the servo holds the target stress on a settled packing", "[verification][solver]") {
  const auto sc = scene("servo.toml", "0.8 s", 1);
  const auto out = (cli_dir() / "servo.h5").string();
  const Run r = solver(sc + " -q -o " + out);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto stress = column(out, "wall.top.normal_stress [Pa]");
  const auto floor_fz = column(out, "wall.floor.fz [N]");
  // Mean over the last 50 ms within 3 % of 10 kPa; the floor carries the plate's push plus the
  // spheres' weight minus side-wall friction: of the same order and downward.
  double mean = 0;
  for (size_t k = stress.size() - 50; k < stress.size(); ++k)
    mean += stress[k] / 50;
  CHECK(mean == Approx(1e4).epsilon(0.03));
  CHECK(floor_fz.back() < 0);
  CHECK(std::abs(floor_fz.back()) == Approx(1e4 * 0.05 * 0.05).epsilon(0.3));
  for (double x : last_positions(out))
    CHECK(std::isfinite(x));
}

TEST_CASE("a dead-weight top wall (load, mass) carries its load on a packing", "[verification][solver]") {
  // The servo's box with the top wall a 25 N dead weight (10 kPa on its 50 x 50 mm) of 2 kg
  // instead: over its last 0.2 s its mean push is the load less M dv/dt, the load to 1 %.
  const std::string box = kBox;
  const auto sc = scene("weight.toml", "0.8 s", 1, "", box.substr(0, box.find("servo_stress")) + "load = \"25 N\"\nmass = 2\n");
  const auto out = (cli_dir() / "weight.h5").string();
  const Run r = solver(sc + " -q -o " + out);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto stress = column(out, "wall.top.normal_stress [Pa]"), z = column(out, "wall.top.z [m]");
  double mean = 0;
  for (size_t k = stress.size() - 200; k < stress.size(); ++k)
    mean += stress[k] / 200;
  CHECK(mean == Approx(1e4).epsilon(0.01));
  CHECK(z.back() < 0.1); // it came down on the packing
  CHECK(z.back() > 0.0052); // above the 200 spheres packed solid (5.2 mm over the base)
}

TEST_CASE("a killed run resumes from its checkpoint and ends bit-identical", "[verification][solver]") {
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    const auto sc = scene("resume" + std::to_string(threads) + ".toml", "0.15 s", threads);
    const auto full = (cli_dir() / ("full" + std::to_string(threads) + ".h5")).string();
    const auto cut = (cli_dir() / ("cut" + std::to_string(threads) + ".h5")).string();
    REQUIRE(solver(sc + " -q -o " + full).code == 0);
    const Run k = solver(sc + " -q -o " + cut + " --stop-after 5000");
    CHECK(k.code == 3);
    CHECK_FALSE(fs::exists(cut)); // no final file from a killed run
    CHECK(fs::exists(cut + ".checkpoint"));
    // Frames in the partial file beyond its checkpoint's, with a gap before them (as an older
    // solver's killed run could leave): the resumed run replaces or removes them all.
    const auto full_frames = interlock::run_frame_groups(interlock::H5File::open(full)).size();
    {
      auto f = interlock::H5File::open_rw(cut + ".partial");
      const auto held = interlock::run_frame_groups(f).size();
      REQUIRE(held + 1 < full_frames);
      for (size_t k : {held + 1, full_frames + 5}) {
        const auto g = interlock::frame_group(static_cast<long>(k));
        f.write(g + "/spheres/position", std::vector<double>{-1, -1, -1}, 3);
        f.attr(g, "time", -1.0);
      }
    }
    const Run r = solver(sc + " -q -o " + cut + " --resume");
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(interlock::run_frame_groups(interlock::H5File::open(cut)).size() == full_frames);
    CHECK(last_positions(cut) == last_positions(full));
    CHECK(column(cut, "kinetic_energy [J]") == column(full, "kinetic_energy [J]"));
    CHECK_FALSE(fs::exists(cut + ".checkpoint"));
    // Every frame, those written before the kill too: the same count, times and states.
    const auto frames = [](const std::string& run) {
      const auto f = interlock::H5File::open(run);
      std::vector<double> t;
      for (int k = 0;; ++k) {
        const std::string g = interlock::frame_group(k);
        if (!f.exists(g))
          break;
        t.push_back(f.attr_number(g, "time"));
        t.push_back(f.read_f64(g + "/spheres/position").at(0));
      }
      return t;
    };
    CHECK(frames(full).size() >= 8);
    CHECK(frames(cut) == frames(full));
  }
}

TEST_CASE("same scene and seed give the same run, on any thread count and with --threads auto",
          "[verification][solver]") {
  const auto sc = scene("det.toml", "0.05 s", 2);
  const auto a = (cli_dir() / "det_a.h5").string(), b = (cli_dir() / "det_b.h5").string(),
             one = (cli_dir() / "det_1.h5").string(), three = (cli_dir() / "det_3.h5").string(),
             share = (cli_dir() / "det_auto.h5").string();
  REQUIRE(solver(sc + " -q -o " + a).code == 0);
  REQUIRE(solver(sc + " -q -o " + b).code == 0);
  REQUIRE(solver(sc + " -q -o " + one + " --threads 1").code == 0);
  REQUIRE(solver(sc + " -q -o " + three + " --threads 3").code == 0);
  REQUIRE(solver(sc + " -q -o " + share + " --threads auto").code == 0);
  CHECK(last_positions(a) == last_positions(b));
  CHECK(last_positions(one) == last_positions(a));
  CHECK(last_positions(three) == last_positions(a));
  CHECK(last_positions(share) == last_positions(a));
  CHECK(column(three, "wall.top.normal_stress [Pa]") == column(a, "wall.top.normal_stress [Pa]"));
  CHECK(column(three, "wall.floor.fz [N]") == column(a, "wall.floor.fz [N]"));
  for (const char* bad : {"0", "two", "300", "2x"}) {
    fs::remove(one);
    const Run r = solver(sc + " -q -o " + one + " --threads " + bad);
    INFO(bad << " -> " << r.err);
    CHECK(r.code != 0);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains("--threads") && Contains(bad));
    CHECK_FALSE(fs::exists(one));
  }
}

TEST_CASE("the auto thread count: a thread more for most of a free core, one less when others need it", "[solver]") {
  using interlock::solver::next_threads;
  CHECK(next_threads(1, 2, 1.95) == 2); // the other job ended
  CHECK(next_threads(1, 2, 1.0) == 1);  // one core busy elsewhere
  CHECK(next_threads(2, 2, 1.0) == 1);  // another job started
  CHECK(next_threads(2, 2, 1.7) == 2);  // a little load elsewhere: keep both
  CHECK(next_threads(1, 8, 5.1) == 5);
  CHECK(next_threads(4, 8, 0.2) == 1);
}

TEST_CASE("the auto thread count under a container's CPU quota: the quota's cores, its usage", "[solver]") {
  using namespace interlock::solver;
  // Fake cgroup mounts: the top-level files a container with its own cgroup namespace sees.
  auto mount = [](const std::string& name, const std::vector<std::pair<std::string, std::string>>& files) {
    const fs::path d = cli_dir() / ("cgroup-" + name);
    fs::remove_all(d);
    for (const auto& [file, text] : files) {
      fs::create_directories((d / file).parent_path());
      std::ofstream(d / file) << text;
    }
    return d.string();
  };
  const std::string v2 = mount("v2", {{"cpu.max", "200000 100000\n"}, {"cpu.stat", "usage_usec 2500000\nuser_usec 2000000\n"}});
  CHECK(quota_cores(v2) == 2);
  CHECK(cgroup_usage(v2) == Approx(2.5));
  CHECK(quota_cores(mount("v2-half", {{"cpu.max", "150000 100000\n"}})) == 1); // whole cores, at least one
  CHECK(quota_cores(mount("v2-small", {{"cpu.max", "20000 100000\n"}})) == 1);
  CHECK(quota_cores(mount("v2-none", {{"cpu.max", "max 100000\n"}})) == 0);
  const std::string v1 = mount("v1", {{"cpu/cpu.cfs_quota_us", "300000\n"}, {"cpu/cpu.cfs_period_us", "100000\n"},
                                      {"cpuacct/cpuacct.usage", "1500000000\n"}});
  CHECK(quota_cores(v1) == 3);
  CHECK(cgroup_usage(v1) == Approx(1.5));
  CHECK(quota_cores(mount("v1-none", {{"cpu,cpuacct/cpu.cfs_quota_us", "-1\n"}, {"cpu,cpuacct/cpu.cfs_period_us", "100000\n"}})) == 0);
  const std::string empty = mount("empty", {{"unrelated", "x"}});
  CHECK(quota_cores(empty) == 0);
  CHECK(cgroup_usage(empty) < 0);
  CHECK(quota_cores(mount("garbage", {{"cpu.max", "lots\n"}})) == 0);

  // The share takes the quota's cores (never more than the machine's), none without a quota.
  const int procs = std::max(1, omp_get_num_procs());
  CHECK(ThreadShare(2.0, mount("v2-one", {{"cpu.max", "100000 100000\n"}, {"cpu.stat", "usage_usec 0\n"}})).cores() == 1);
  CHECK(ThreadShare(2.0, v2).cores() == std::min(procs, 2));
  CHECK(ThreadShare(2.0, empty).cores() == procs);
  // A quota without a readable usage: no measuring (the host's /proc/stat would mislead), all its cores.
  const ThreadShare blind(2.0, mount("v2-blind", {{"cpu.max", "100000 100000\n"}}));
  CHECK(blind.threads() == 1);
  CHECK(blind.cores() == 1);
}

TEST_CASE("bad scenes: one line naming the key, non-zero exit, no run file", "[solver][errors]") {
  const auto out = (cli_dir() / "bad.h5").string();
  struct Case {
    std::string extra, expect;
  };
  const Case cases[] = {
      {"[wall.floor2]\nnormall = [0, 0, 1]\n", "normall"},
      {"[spheres.more]\ncount = 3\nradius = \"-1 mm\"\n", "radius"},
      {"[spheres.more]\ncount = 3\nradius = \"2 kPa\"\n", "stress"},
      {"[walls.x]\nnormal = [0, 0, 1]\n", "unknown section"},
      {"[grid.g]\nfile = \"/nonexistent/grid.h5\"\nmaterial = \"agg\"\n", "/nonexistent/grid.h5"},
      {"[material.steel]\ndensity = 7800\n[wall.z]\nmaterial = \"steel\"\n[contact.default]\n", "contact"},
      {"[wall.q]\nnormal = [0, 0, 0]\nmaterial = \"wall\"\n", "normal"},
      {"[wall.q]\nmaterial = \"rubber\"\n", "rubber"},
      {"[spheres.more]\ncount = 3\nradius = \"nan mm\"\n", "not a finite"},
      {"[wall.lid]\npoint = [0, 0, 0.2]\nnormal = [0, 0, -1]\nservo_stress = \"5 kPa\"\nservo_area = 0.01\n"
       "load = \"20 N\"\nmaterial = \"wall\"\n", "load = '20 N'"},
      {"[wall.lid]\npoint = [0, 0, 0.2]\nnormal = [0, 0, -1]\nload = \"-20 N\"\nmaterial = \"wall\"\n", "load"},
      // a speed written as a length: refused, naming the key and the dimension it wants
      {"[wall.q]\nvelocity = \"0 0 -5 mm\"\nmaterial = \"wall\"\n", "velocity"},
      {"[wall.q]\nvelocity = \"0 0 -5 mm\"\nmaterial = \"wall\"\n", "expected a velocity"},
  };
  for (const auto& c : cases) {
    fs::remove(out);
    const auto sc = scene("bad.toml", "0.01 s", 1, "\n" + c.extra);
    const Run r = solver(sc + " -q -o " + out);
    INFO(c.extra << " -> " << r.err);
    CHECK(r.code != 0);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(c.expect));
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(out + ".partial"));
  }
  const Run m = solver("/nonexistent/scene.toml -o " + out);
  CHECK(m.code != 0);
  CHECK_THAT(m.err, Contains("/nonexistent/scene.toml"));
}

TEST_CASE("spheres thrown kilometres apart (a step far too long, no damping) do not exhaust the neighbour grid", "[solver]") {
  // Before the grid's cells grew with the spread, this run ended in std::bad_alloc.
  const auto out = (cli_dir() / "thrown.h5").string();
  const Run r = solver(scene("thrown.toml", "0.5 s", 1, "") + " -q -o " + out + " --set run.dt=5e-3 --set run.local_damping=0");
  INFO(r.err);
  CHECK(r.code == 0);
  REQUIRE(fs::exists(out));
  const auto pos = last_positions(out);
  double far = 0;
  for (double x : pos)
    far = std::max(far, std::abs(x));
  CHECK(far > 100); // metres: the grid would have needed ~1e16 cells of 5.5 mm
}

TEST_CASE("membrane segments servo a packing to the confining stress, and density scaling",
          "[verification][solver]") {
  const std::string text = R"(
[run]
duration = "0.4 s"
local_damping = 0.7
series_interval = "1 ms"
gravity = [0, 0, 0]
density_scaling = DS

[material.agg]
density = 2650
[material.membrane]
density = 7800

[contact.default]
emod = "20 MPa"
kappa = 1.5
mu = 0.5
[contact.frictionless]
between = "agg membrane"
emod = "20 MPa"
kappa = 1.5
mu = 0

[spheres.bed]
count = 120
radius = "3 mm"
region_lo = [-0.02, -0.02, 0.0]
region_hi = [0.02, 0.02, 0.06]
seed = 5

[membrane.m]
radius = "30 mm"
height = "60 mm"
layers = 2
segments = 8
pressure = "5 kPa"
gain = 2e-5
max_speed = 0.2

[wall.floor]
material = "membrane"
[wall.top]
point = [0, 0, 0.06]
normal = [0, 0, -1]
half_u = "40 mm"
half_v = "40 mm"
material = "membrane"
servo_stress = "5 kPa"
servo_area = 0.0028274
servo_gain = 2e-5
servo_max_speed = 0.2
)";
  auto write = [&](const std::string& name, const std::string& ds) {
    std::string t = text;
    t.replace(t.find("DS"), 2, ds);
    const auto p = cli_dir() / name;
    std::ofstream(p) << t;
    return p.string();
  };
  const auto out = (cli_dir() / "membrane.h5").string();
  const Run r = solver(write("membrane.toml", "1") + " -q -o " + out);
  INFO(r.err);
  REQUIRE(r.code == 0);
  // Every segment that touches the packing ends near 5 kPa; together they average it.
  double mean = 0;
  int touching = 0;
  for (int l = 0; l < 2; ++l)
    for (int k = 0; k < 8; ++k) {
      const auto s = column(out, "wall.m." + std::to_string(l) + "." + std::to_string(k) + ".normal_stress [Pa]");
      double m = 0;
      for (size_t q = s.size() - 50; q < s.size(); ++q)
        m += s[q] / 50;
      if (m > 0) {
        mean += m;
        ++touching;
      }
      // Segments move radially only: their points stay on their own ray.
      const auto x = column(out, "wall.m." + std::to_string(l) + "." + std::to_string(k) + ".x [m]");
      const auto y = column(out, "wall.m." + std::to_string(l) + "." + std::to_string(k) + ".y [m]");
      const double th = 2 * M_PI * (k + 0.5) / 8;
      CHECK(std::abs(-std::sin(th) * x.back() + std::cos(th) * y.back()) < 1e-12);
    }
  REQUIRE(touching >= 8);
  CHECK(mean / touching == Approx(5e3).epsilon(0.1));
  // Density scaling by 100 makes the critical time step 10 times longer.
  const auto out100 = (cli_dir() / "membrane100.h5").string();
  REQUIRE(solver(write("membrane100.toml", "100") + " -q -o " + out100).code == 0);
  const double dt1 = interlock::H5File::open(out).attr_number("/", "dt");
  const double dt100 = interlock::H5File::open(out100).attr_number("/", "dt");
  CHECK(dt100 / dt1 == Approx(10).epsilon(1e-6));
  CHECK(interlock::H5File::open(out100).attr_number("/", "density_scaling") == 100);
}

TEST_CASE("contact parts come from the registry, unknown names are refused", "[solver][errors]") {
  const auto out = (cli_dir() / "parts.h5").string();
  const auto ok = scene("parts_ok.toml", "0.01 s", 1, "\n[contact.agg-agg]\nbetween = \"agg agg\"\nrolling = \"elastic_plastic\"\nmu_r = 0.1\n");
  CHECK(solver(ok + " -q -o " + out).code == 0);
  const auto bad = scene("parts_bad.toml", "0.01 s", 1, "\n[contact.agg-agg]\nbetween = \"agg agg\"\nrolling = \"sticky\"\n");
  const Run r = solver(bad + " -q -o " + out);
  CHECK(r.code != 0);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("sticky") && Contains("elastic_plastic"));
  const auto zero = scene("parts_zero.toml", "0.01 s", 1, "\n[contact.agg-agg]\nbetween = \"agg agg\"\nrolling = \"elastic_plastic\"\n");
  CHECK_THAT(solver(zero + " -q -o " + out).err, Contains("mu_r"));
}

TEST_CASE("a bonded grid on a floor: two threads reproduce themselves and one thread bit for bit", "[verification][solver]") {
  interlock::ParamSet p;
  interlock::gridgen::declare_grid_params(p);
  p.set("apertures-md", "2", "t");
  p.set("apertures-cmd", "2", "t");
  p.set("bond.md.emod", "800", "t");
  p.set("bond.cmd.emod", "600", "t");
  p.set("bond.cross.emod", "600", "t");
  p.set("bond.junction.emod", "800", "t");
  const auto grid = (cli_dir() / "g22.h5").string();
  interlock::write_specimen(grid, interlock::gridgen::generate(interlock::gridgen::grid_spec(p)));
  auto sc = [&](int threads) {
    const auto path = cli_dir() / ("grid" + std::to_string(threads) + ".toml");
    std::ofstream(path) << "[run]\nduration = \"0.002 s\"\nlocal_damping = 0.3\nthreads = " << threads
                        << "\n[material.grid]\ndensity = 972\n[contact.default]\nemod = \"600 MPa\"\nmu = 0.44\n"
                        << "[grid.g]\nfile = \"" << grid << "\"\noffset = [0, 0, 0.003]\n[wall.floor]\nmaterial = \"grid\"\n";
    return path.string();
  };
  const auto a = (cli_dir() / "grid_a.h5").string(), b = (cli_dir() / "grid_b.h5").string(),
             c = (cli_dir() / "grid_c.h5").string();
  REQUIRE(solver(sc(2) + " -q -o " + a).code == 0);
  REQUIRE(solver(sc(2) + " -q -o " + b).code == 0);
  REQUIRE(solver(sc(1) + " -q -o " + c).code == 0);
  const auto pa = last_positions(a), pb = last_positions(b), pc = last_positions(c);
  CHECK(pa == pb);
  REQUIRE(pa.size() == pc.size());
  REQUIRE(pa.size() > 100);
  CHECK(pa == pc); // every sphere's loads are summed in the one-thread order: the same bits
}

TEST_CASE("density and mass scaling slow the dynamics and keep the weight", "[verification][solver]") {
  // One sphere of 5 mm (mass m) with density scaling 4 and its material's mass scaling 100: in free
  // fall it accelerates at g / 400; resting on a floor it pushes with its real weight m g.
  const double r = 0.005, m = 2650 * 4.0 / 3.0 * M_PI * r * r * r, g = 9.81;
  auto scene = [&](const std::string& name, double z0, const std::string& duration) {
    const auto p = cli_dir() / name;
    std::ofstream(p) << "[run]\nduration = \"" << duration << "\"\ndensity_scaling = 4\nlocal_damping = 0.7\n"
                     << "series_interval = \"1 ms\"\n[material.agg]\ndensity = 2650\nmass_scaling = 100\n"
                     << "[material.wall]\n[contact.default]\nemod = \"20 MPa\"\nmu = 0.5\n"
                     << "[spheres.s]\nfile = \"" << (cli_dir() / (name + ".xyzr")).string() << "\"\n"
                     << "[wall.floor]\nmaterial = \"wall\"\n";
    std::ofstream(cli_dir() / (name + ".xyzr")) << "0 0 " << z0 << " " << r << "\n";
    return p.string();
  };
  const auto fall = (cli_dir() / "fall.h5").string(), rest = (cli_dir() / "rest.h5").string();
  REQUIRE(solver(scene("fall.toml", 1.0, "0.2 s") + " -q -o " + fall).code == 0);
  const auto f5 = interlock::H5File::open(fall);
  // Local damping acts on free fall too (PFC): a = (1 - alpha) g / 400, except in the first step
  // (velocity zero, so no damping): v = g/400 (0.3 t + 0.7 dt).
  const auto v = f5.read_f64("/frames/000001/spheres/velocity");
  const double t = f5.attr_number("/frames/000001", "time"), dt = f5.attr_number("/", "dt");
  CHECK(v[2] == Approx(-g / 400 * (0.3 * t + 0.7 * dt)).epsilon(1e-6));
  REQUIRE(solver(scene("rest.toml", r, "1 s") + " -q -o " + rest).code == 0);
  CHECK(column(rest, "wall.floor.fz [N]").back() == Approx(-m * g).epsilon(1e-3));
}
