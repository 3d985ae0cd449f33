#include "interlock/core/error.hpp"
#include "interlock/core/params.hpp"
#include "interlock/core/units.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

using namespace interlock;
using Catch::Matchers::Contains;

TEST_CASE("quantities convert to SI and reject wrong units", "[units]") {
  CHECK(parse_quantity("65 mm", Dim::Length, "", "t") == Approx(0.065));
  CHECK(parse_quantity("65", Dim::Length, "mm", "t") == Approx(0.065));
  CHECK(parse_quantity("0.065", Dim::Length, "", "t") == Approx(0.065));
  CHECK(parse_quantity("50 kPa", Dim::Stress, "", "t") == Approx(5e4));
  CHECK(parse_quantity("4e4 MPa", Dim::Stress, "MPa", "t") == Approx(4e10));
  CHECK(parse_quantity("1.5 g/cm3", Dim::Density, "", "t") == Approx(1500));
  CHECK(parse_quantity("90 deg", Dim::Angle, "", "t") == Approx(std::acos(0.0)));
  CHECK(parse_quantity("2.5 mm/s", Dim::Velocity, "", "t") == Approx(2.5e-3));
  CHECK(parse_quantity("2.5", Dim::Velocity, "mm/s", "t") == Approx(2.5e-3));
  CHECK(parse_quantity("1 mm/min", Dim::Velocity, "mm/s", "t") == Approx(1e-3 / 60));
  CHECK(parse_quantity("0.3", Dim::Velocity, "", "t") == Approx(0.3));
  CHECK(parse_quantity("-9.81 m/s2", Dim::Acceleration, "", "t") == Approx(-9.81));
  CHECK(parse_quantity("3.5", Dim::Mass, "kg", "t") == Approx(3.5));
  CHECK(parse_quantity("350 g", Dim::Mass, "kg", "t") == Approx(0.35));
  CHECK(parse_quantity("150 cm2", Dim::Area, "m2", "t") == Approx(0.015));
  CHECK(parse_quantity("10 %/min", Dim::Rate, "1/s", "t") == Approx(0.1 / 60));
  CHECK(parse_quantity("2", Dim::Rate, "1/s", "t") == Approx(2.0));
  // a strain rate written as a bare percentage, a mass as a force: refused, naming the key
  CHECK_THROWS_WITH(parse_quantity("10 %", Dim::Rate, "1/s", "strain_rate"),
                    Contains("strain_rate") &&
                        Contains("'%' is for a dimensionless number, expected a rate (e.g. 1/s)"));
  CHECK_THROWS_WITH(parse_quantity("34 N", Dim::Mass, "kg", "platen_mass"),
                    Contains("platen_mass") && Contains("'N' is for a force, expected a mass"));
  // a rate written as a length (the displacement a second) is refused, naming the key
  CHECK_THROWS_WITH(parse_quantity("2.5 mm", Dim::Velocity, "mm/s", "shear_rate"),
                    Contains("shear_rate") && Contains("length") && Contains("velocity"));
  CHECK_THROWS_WITH(parse_quantity("65 kPa", Dim::Length, "mm", "aperture"),
                    Contains("aperture") && Contains("stress"));
  CHECK_THROWS_WITH(parse_quantity("nan", Dim::Length, "mm", "x"), Contains("not a finite"));
  CHECK_THROWS_WITH(parse_quantity("inf", Dim::Length, "mm", "x"), Contains("not a finite"));
  CHECK_THROWS_WITH(parse_quantity("abc", Dim::Length, "mm", "x"), Contains("not a number"));
  CHECK_THROWS_WITH(parse_quantity("3 parsecs", Dim::Length, "mm", "x"), Contains("unknown unit"));
}

namespace {
ParamSet sample() {
  ParamSet p;
  p.real("size", "2", Dim::Length, "mm", 0, 100, true, "a size");
  p.integer("count", 3, 1, 10, "a count");
  p.choice("kind", "a", {"a", "b"}, "a kind");
  return p;
}
} // namespace

TEST_CASE("parameters are declared once, validated and recorded", "[params]") {
  ParamSet p = sample();
  CHECK(p.get_real("size") == Approx(0.002));
  CHECK_FALSE(p.is_set("size"));
  p.set("size", "5 mm", "cli");
  CHECK(p.get_real("size") == Approx(0.005));
  CHECK(p.is_set("size"));
  CHECK_THROWS_WITH(p.set("size", "0", "cli"), Contains("size") && Contains("out of range"));
  CHECK_THROWS_WITH(p.set("size", "-1", "cli"), Contains("'-1'"));
  CHECK_THROWS_WITH(p.set("size", "200", "cli"), Contains("<= 100"));
  CHECK_THROWS_WITH(p.set("count", "2.5", "cli"), Contains("whole number"));
  CHECK_THROWS_WITH(p.set("kind", "c", "cli"), Contains("not one of: a, b"));
  CHECK_THROWS_WITH(p.set("nosuch", "1", "cli"), Contains("unknown key") && Contains("nosuch"));
  CHECK_THAT(p.help(), Contains("--size") && Contains("a size") && Contains("[mm]"));
  CHECK_THAT(p.markdown(), Contains("| `count` |"));
  CHECK_THAT(p.markdown(), Contains("| a\\|b |")); // a choice's bar escaped: one table cell
  CHECK_THAT(p.to_toml(), Contains("\"size\" = 0.005"));
}

TEST_CASE("TOML parameter files: values, nesting, unknown keys, syntax errors", "[params]") {
  ParamSet p = sample();
  p.set_toml_text("size = \"7 mm\"\ncount = 4\nkind = \"b\"\n", "t.toml");
  CHECK(p.get_real("size") == Approx(0.007));
  CHECK(p.get_int("count") == 4);
  CHECK(p.get_text("kind") == "b");
  CHECK_THROWS_WITH(p.set_toml_text("colour = 3\n", "t.toml"),
                    Contains("t.toml") && Contains("colour") && Contains("unknown key"));
  CHECK_THROWS_WITH(p.set_toml_text("size = = 3\n", "t.toml"), Contains("line 1"));
  CHECK_THROWS_WITH(p.set_toml_file("/nonexistent/x.toml"), Contains("/nonexistent/x.toml"));
  ParamSet q;
  q.real("bond.md.emod", "1", Dim::Stress, "MPa", 0, 1e9, true, "modulus");
  q.set_toml_text("[bond.md]\nemod = \"2 GPa\"\n", "n.toml");
  CHECK(q.get_real("bond.md.emod") == Approx(2e9));
}
