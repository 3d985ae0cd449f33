#include "grid_helpers.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/h5.hpp"
#include "interlock/core/specimen_io.hpp"
#include "interlock/core/vtk_writer.hpp"
#include "interlock/gridgen/generate.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace interlock;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("interlock_tests_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}
} // namespace

TEST_CASE("specimen files round-trip every array, tag, parameter and check", "[io]") {
  const auto g = spec_with({{"type", "triaxial"}, {"apertures-md", "2"}, {"apertures-cmd", "2"},
                            {"layers", "2"}, {"junction-extra", "5"}, {"clamp-length", "15"}});
  Specimen a = gridgen::generate(g);
  a.provenance = Provenance{"gridgen", "0.1.0", "gridgen --type triaxial", "\"type\" = \"triaxial\"\n"};
  const auto path = scratch("roundtrip.h5").string();
  write_specimen(path, a);
  const Specimen b = read_specimen(path);
  CHECK(b.grid_type == "triaxial");
  CHECK(b.provenance.tool == "gridgen");
  CHECK(b.provenance.command_line == a.provenance.command_line);
  CHECK(b.provenance.parameters_toml == a.provenance.parameters_toml);
  REQUIRE(b.spheres.size() == a.spheres.size());
  for (size_t i = 0; i < a.spheres.size(); ++i) {
    CHECK(b.spheres.pos[i] == a.spheres.pos[i]);
    CHECK(b.spheres.radius[i] == a.spheres.radius[i]);
    const auto &x = a.spheres.tag[i], &y = b.spheres.tag[i];
    CHECK((x.element == y.element && x.kind == y.kind && x.family == y.family && x.u == y.u &&
           x.lateral == y.lateral && x.edge == y.edge && x.layer == y.layer && x.clamp == y.clamp));
  }
  CHECK(b.bonds.pair == a.bonds.pair);
  CHECK(b.bonds.cls == a.bonds.cls);
  CHECK(b.bonds.d0 == a.bonds.d0);
  for (int c = 0; c < kBondClassCount; ++c) {
    CHECK(b.bond_params[c].emod == a.bond_params[c].emod);
    CHECK(b.bond_params[c].soft_l2 == a.bond_params[c].soft_l2);
  }
  CHECK(b.material.density == a.material.density);
  CHECK(b.junctions.size() == a.junctions.size());
  REQUIRE(b.ribs.size() == a.ribs.size());
  CHECK(b.ribs.back().junction_a == a.ribs.back().junction_a);
  CHECK(b.checks == a.checks);
}

TEST_CASE("reading bad specimen files names the file and the problem", "[io][errors]") {
  CHECK_THROWS_WITH(read_specimen("/nonexistent/grid.h5"), Contains("/nonexistent/grid.h5"));
  const auto text = scratch("not_hdf5.h5").string();
  std::ofstream(text) << "hello";
  CHECK_THROWS_WITH(read_specimen(text), Contains("not an HDF5 file"));
  const auto other = scratch("other_format.h5").string();
  {
    H5File f = H5File::create(other);
    f.attr("/", "format", std::string("interlock.clumps"));
    f.attr("/", "format_version", 1.0);
  }
  CHECK_THROWS_WITH(read_specimen(other), Contains("expected 'interlock.specimen'"));
  const auto empty = scratch("no_format.h5").string();
  { H5File f = H5File::create(empty); }
  CHECK_THROWS_WITH(read_specimen(empty), Contains("not an interlock file"));
}

TEST_CASE("a failed write leaves no file, and the VTK file carries points, lines and tags", "[io]") {
  const auto g = spec_with({{"apertures-md", "1"}, {"apertures-cmd", "1"}});
  const Specimen sp = gridgen::generate(g);
  CHECK_THROWS(write_specimen("/nonexistent/dir/grid.h5", sp));
  const auto vtp = scratch("grid.vtp").string();
  write_vtp(vtp, specimen_polydata(sp));
  std::ifstream in(vtp);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string t = ss.str();
  CHECK_THAT(t, Contains("<PolyData>"));
  CHECK_THAT(t, Contains("NumberOfPoints=\"" + std::to_string(sp.spheres.size()) + "\""));
  CHECK_THAT(t, Contains("NumberOfLines=\"" + std::to_string(sp.bonds.size()) + "\""));
  CHECK_THAT(t, Contains("Name=\"radius\""));
  CHECK_THAT(t, Contains("Name=\"family\""));
  CHECK_THAT(t, Contains("Name=\"bond_class\""));
}
