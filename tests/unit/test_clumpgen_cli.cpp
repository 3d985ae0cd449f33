// clumpgen from its command line: synth, single and batch runs, exports, every bad input.
#include "cli_helpers.hpp"
#include "interlock/core/clumps.hpp"

#include <catch2/catch.hpp>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {
Run clumpgen(const std::string& args) { return run_tool(CLUMPGEN_EXE, args); }
} // namespace

TEST_CASE("clumpgen synth, then a clump with every export", "[cli][clumpgen]") {
  const auto d = cli_dir() / "clump1";
  fs::create_directories(d);
  const auto stl = (d / "g.stl").string();
  REQUIRE(clumpgen("synth -q -o " + stl + " --seed 4").code == 0);
  const auto h5 = (d / "clumps.h5").string();
  const Run r = clumpgen(stl + " --ev 0.087 -o " + h5 + " --vtk " + (d / "g.vtp").string() +
                         " --png " + (d / "g.png").string() + " --lammps " + (d / "g.mol").string() +
                         " --xyzr " + (d / "g.txt").string() + " --summary " + (d / "s.csv").string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto lib = interlock::read_clumps(h5);
  REQUIRE(lib.templates.size() == 1);
  const auto& t = lib.templates[0];
  CHECK(t.name == "g");
  CHECK(t.fidelity.ev <= 0.087);
  CHECK(t.method == "greedy");
  CHECK(t.source_hash.rfind("fnv1a64:", 0) == 0);
  CHECK(lib.provenance.tool == "clumpgen");
  CHECK_THAT(slurp(d / "g.mol"), Contains(std::to_string(t.spheres.size()) + " atoms") &&
                                     Contains(" mass") && Contains(" inertia") &&
                                     Contains("Diameters"));
  CHECK(lines(slurp(d / "g.txt")) == static_cast<int>(t.spheres.size()) + 1);
  CHECK(slurp(d / "g.png").substr(1, 3) == "PNG");
  CHECK_THAT(slurp(d / "g.vtp"), Contains("NumberOfPolys"));
  CHECK(lines(slurp(d / "s.csv")) == 2);
}

TEST_CASE("clumpgen batch: a folder becomes one library, threads do not change it", "[cli][clumpgen]") {
  const auto d = cli_dir() / "batch";
  fs::create_directories(d);
  REQUIRE(clumpgen("synth -q --count 3 -o " + (d / "scans").string()).code == 0);
  const auto one = (d / "one.h5").string(), two = (d / "two.h5").string();
  REQUIRE(clumpgen((d / "scans").string() + " -q --threads 1 -o " + one + " --summary " +
                   (d / "s.csv").string()).code == 0);
  REQUIRE(clumpgen((d / "scans").string() + " -q --threads 2 -o " + two).code == 0);
  const auto a = interlock::read_clumps(one), b = interlock::read_clumps(two);
  REQUIRE(a.templates.size() == 3);
  for (size_t i = 0; i < 3; ++i)
    CHECK(a.templates[i].spheres == b.templates[i].spheres);
  CHECK(lines(slurp(d / "s.csv")) == 4);
}

TEST_CASE("clumpgen bad input: one line, non-zero exit, no output", "[cli][clumpgen][errors]") {
  const auto d = cli_dir() / "bad";
  fs::create_directories(d);
  const auto good = (d / "good.stl").string();
  REQUIRE(clumpgen("synth -q -o " + good).code == 0);
  const auto empty = (d / "empty.stl").string();
  std::ofstream(empty) << "solid e\nendsolid e\n";
  const auto open = (d / "open.stl").string();
  {
    // A cube missing one face: three... four boundary edges.
    std::ofstream f(open);
    f << "solid o\n";
    const double v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const int t[11][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                          {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}};
    for (const auto& tri : t) {
      f << "facet normal 0 0 0\nouter loop\n";
      for (int k : tri)
        f << "vertex " << v[k][0] << " " << v[k][1] << " " << v[k][2] << "\n";
      f << "endloop\nendfacet\n";
    }
    f << "endsolid o\n";
  }
  const auto xyz = (d / "scan.xyz").string();
  std::ofstream(xyz) << "0 0 0\n";
  const auto out = (d / "clumps.h5").string();
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"/nonexistent/scan.stl", "no such file"},
      {empty, "empty mesh"},
      {open, "--repair"},
      {good + " --ev 0", "--ev"},
      {good + " --ev -0.1", "--ev"},
      {good + " --ev 1.5", "--ev"},
      {xyz, "unknown mesh format"},
      {good + " --method magic", "magic"},
      {good + " --size -3", "--size"},
      {good + " --ev nan", "--ev"},
      {"", "no input mesh"},
  };
  for (const auto& c : cases) {
    fs::remove(out);
    const Run r = clumpgen(c.args + " -o " + out);
    INFO(c.args << " -> " << r.err);
    CHECK(r.code != 0);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(c.expect));
    CHECK_FALSE(fs::exists(out));
  }
  CHECK(clumpgen(open + " --repair -q -o " + out).code == 0);
  CHECK(fs::exists(out));
}
