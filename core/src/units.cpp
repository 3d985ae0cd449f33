#include "interlock/core/units.hpp"

#include "interlock/core/error.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace interlock {
namespace {

struct UnitRow {
  std::string_view name;
  Dim dim;
  double factor;
};

constexpr double kPi = 3.14159265358979323846;

constexpr std::array<UnitRow, 46> kUnits{{
    {"m", Dim::Length, 1.0},          {"cm", Dim::Length, 1e-2},
    {"mm", Dim::Length, 1e-3},        {"um", Dim::Length, 1e-6},
    {"Pa", Dim::Stress, 1.0},         {"kPa", Dim::Stress, 1e3},
    {"MPa", Dim::Stress, 1e6},        {"GPa", Dim::Stress, 1e9},
    {"kg/m3", Dim::Density, 1.0},     {"kg/m^3", Dim::Density, 1.0},
    {"g/cm3", Dim::Density, 1e3},     {"N", Dim::Force, 1.0},
    {"kN", Dim::Force, 1e3},          {"N/m", Dim::Stiffness, 1.0},
    {"kN/m", Dim::Stiffness, 1e3},    {"MN/m", Dim::Stiffness, 1e6},
    {"N/m3", Dim::LineStiffness, 1.0}, {"N/m^3", Dim::LineStiffness, 1.0},
    {"s", Dim::Time, 1.0},            {"ms", Dim::Time, 1e-3},
    {"us", Dim::Time, 1e-6},          {"min", Dim::Time, 60.0},
    {"rad", Dim::Angle, 1.0},         {"deg", Dim::Angle, kPi / 180.0},
    {"m/s", Dim::Velocity, 1.0},      {"cm/s", Dim::Velocity, 1e-2},
    {"mm/s", Dim::Velocity, 1e-3},    {"mm/min", Dim::Velocity, 1e-3 / 60.0},
    {"m/min", Dim::Velocity, 1.0 / 60.0}, {"m/s2", Dim::Acceleration, 1.0},
    {"m/s^2", Dim::Acceleration, 1.0}, {"kg", Dim::Mass, 1.0},
    {"g", Dim::Mass, 1e-3},           {"t", Dim::Mass, 1e3},
    {"m2", Dim::Area, 1.0},           {"m^2", Dim::Area, 1.0},
    {"cm2", Dim::Area, 1e-4},         {"mm2", Dim::Area, 1e-6},
    {"1/s", Dim::Rate, 1.0},          {"1/min", Dim::Rate, 1.0 / 60.0},
    {"%/s", Dim::Rate, 1e-2},         {"%/min", Dim::Rate, 1e-2 / 60.0},
    {"-", Dim::None, 1.0},            {"%", Dim::None, 1e-2},
    {"1", Dim::None, 1.0},            {"", Dim::None, 1.0},
}};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
    s.remove_suffix(1);
  return s;
}

} // namespace

const char* dim_name(Dim d) {
  switch (d) {
  case Dim::None: return "dimensionless";
  case Dim::Length: return "length";
  case Dim::Stress: return "stress";
  case Dim::Density: return "density";
  case Dim::Force: return "force";
  case Dim::Stiffness: return "stiffness";
  case Dim::LineStiffness: return "stiffness per area";
  case Dim::Time: return "time";
  case Dim::Angle: return "angle";
  case Dim::Velocity: return "velocity";
  case Dim::Acceleration: return "acceleration";
  case Dim::Mass: return "mass";
  case Dim::Area: return "area";
  case Dim::Rate: return "rate";
  }
  return "?";
}

const char* si_unit(Dim d) {
  switch (d) {
  case Dim::None: return "-";
  case Dim::Length: return "m";
  case Dim::Stress: return "Pa";
  case Dim::Density: return "kg/m3";
  case Dim::Force: return "N";
  case Dim::Stiffness: return "N/m";
  case Dim::LineStiffness: return "N/m3";
  case Dim::Time: return "s";
  case Dim::Angle: return "rad";
  case Dim::Velocity: return "m/s";
  case Dim::Acceleration: return "m/s2";
  case Dim::Mass: return "kg";
  case Dim::Area: return "m2";
  case Dim::Rate: return "1/s";
  }
  return "?";
}

namespace {
// The dimension as a noun phrase for messages: "a length", "a dimensionless number".
std::string a_quantity(Dim d) {
  return d == Dim::None ? std::string("a dimensionless number") : std::string("a ") + dim_name(d);
}
} // namespace

double unit_factor(std::string_view unit, Dim d, const std::string& where) {
  unit = trim(unit);
  for (const auto& row : kUnits) {
    if (row.name == unit) {
      if (row.dim != d && !(d == Dim::None && unit.empty()))
        fail(where, "unit '" + std::string(unit) + "' is for " + a_quantity(row.dim) + ", expected " +
                        a_quantity(d) + " (e.g. " + si_unit(d) + ")");
      return row.factor;
    }
  }
  fail(where, "unknown unit '" + std::string(unit) + "' (expected " + a_quantity(d) + ", e.g. " +
                  si_unit(d) + ")");
}

double parse_quantity(std::string_view text, Dim d, std::string_view default_unit,
                      const std::string& where) {
  const std::string_view s = trim(text);
  double value = 0.0;
  const auto* first = s.data();
  const auto* last = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr == first)
    fail(where, "'" + std::string(text) + "' is not a number");
  if (!std::isfinite(value))
    fail(where, "'" + std::string(text) + "' is not a finite number");
  std::string_view unit = trim(std::string_view(ptr, static_cast<size_t>(last - ptr)));
  if (unit.empty())
    unit = default_unit.empty() ? std::string_view(si_unit(d)) : default_unit;
  return value * unit_factor(unit, d, where);
}

std::string units_markdown() {
  // One row per dimension, in the order the table first names it.
  std::string out = "| dimension | units |\n|---|---|\n";
  for (size_t i = 0; i < kUnits.size(); ++i) {
    const Dim d = kUnits[i].dim;
    bool first = true;
    for (size_t j = 0; j < i && first; ++j)
      first = kUnits[j].dim != d;
    if (!first)
      continue;
    out += std::string("| ") + dim_name(d) + " |";
    const char* sep = " ";
    for (const auto& row : kUnits)
      if (row.dim == d && !row.name.empty()) {
        out += sep + std::string("`") + std::string(row.name) + "`";
        sep = ", ";
      }
    out += " |\n";
  }
  return out;
}

} // namespace interlock
