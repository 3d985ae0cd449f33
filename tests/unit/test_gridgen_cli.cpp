// gridgen from its command line: the happy paths and every bad input of the issue.
#include "cli_helpers.hpp"

#include <catch2/catch.hpp>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {
fs::path dir() { return cli_dir(); }
Run gridgen(const std::string& args) { return run_tool(GRIDGEN_EXE, args); }
} // namespace

TEST_CASE("gridgen --aperture 65 --type biaxial just works", "[cli]") {
  const auto out = dir() / "g65.h5";
  const auto png = dir() / "g65.png";
  const auto vtp = dir() / "g65.vtp";
  fs::remove(out);
  const Run r = gridgen("--aperture 65 --type biaxial -o " + out.string() + " --vtk " +
                        vtp.string() + " --png " + png.string());
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(fs::exists(out));
  CHECK(fs::exists(vtp));
  REQUIRE(fs::exists(png));
  CHECK(slurp(png).substr(1, 3) == "PNG");
  CHECK_THAT(r.out, Contains("components") && Contains("stiffness.MD"));
  const Run t = gridgen("--type triaxial --aperture 75 -q -o " + (dir() / "t75.h5").string());
  CHECK(t.code == 0);
  CHECK(t.out.empty());
  CHECK(t.err.empty());
  CHECK(fs::exists(dir() / "t75.h5"));
}

TEST_CASE("gridgen --list-presets shows the seed grids", "[cli]") {
  const Run r = gridgen("--list-presets");
  CHECK(r.code == 0);
  for (const char* p : {"seed000-biaxial65", "seed001-biaxial40", "seed003-square65",
                        "seed003-triangular75", "seed004-rect46x64", "seed004-triangular60"})
    CHECK_THAT(r.out, Contains(p));
}

TEST_CASE("gridgen parameters from TOML, and --help lists them with units", "[cli]") {
  const auto toml = dir() / "p.toml";
  std::ofstream(toml) << "aperture = \"40 mm\"\n[bond.md]\nemod = \"800 MPa\"\n";
  const auto out = dir() / "toml.h5";
  const Run r = gridgen("--params " + toml.string() + " -q -o " + out.string());
  CHECK(r.code == 0);
  CHECK(fs::exists(out));
  const Run h = gridgen("--help");
  CHECK(h.code == 0);
  CHECK_THAT(h.out, Contains("--rib-width-mid") && Contains("[mm]") && Contains("--bond.md.emod"));
}

TEST_CASE("gridgen bad input: one line, non-zero exit, no output file", "[cli][errors]") {
  const auto out = dir() / "bad.h5";
  const auto toml = dir() / "bad.toml";
  std::ofstream(toml) << "colour = \"red\"\n";
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"--aperture -65", "'-65'"},
      {"--aperture 0", "aperture = '0'"},
      {"--rib-thickness 0", "rib-thickness"},
      {"--rib-width-mid -1", "rib-width-mid"},
      {"--aperture nan", "not a finite"},
      {"--aperture 10 --rib-width-junction 12", "no aperture"},
      {"--type hexagonal", "hexagonal"},
      {"--preset nosuch", "unknown preset"},
      {"--apertures 4by3", "4by3"},
      {"--aperture 65kPa", "stress"},
      {"--params " + toml.string(), "colour"},
      {"--params /nonexistent/p.toml", "/nonexistent/p.toml"},
      {"--nosuchflag 3", "nosuchflag"},
      {"--set across=0", "across"},
  };
  for (const auto& c : cases) {
    fs::remove(out);
    const Run r = gridgen(c.args + " -o " + out.string());
    INFO(c.args << " -> " << r.err);
    CHECK(r.code != 0);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(c.expect));
    CHECK_FALSE(fs::exists(out));
  }
  // An unwritable output path: named, and nothing written anywhere.
  const Run u = gridgen("-o /nonexistent/dir/grid.h5");
  CHECK(u.code != 0);
  CHECK(lines(u.err) == 1);
  CHECK_THAT(u.err, Contains("/nonexistent/dir/grid.h5"));
  const Run v = gridgen("-o " + out.string() + " --png /nonexistent/dir/g.png");
  CHECK(v.code != 0);
  CHECK_THAT(v.err, Contains("/nonexistent/dir/g.png"));
  CHECK_FALSE(fs::exists(out));
}
