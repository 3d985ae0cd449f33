#pragma once
// Quantities with units: "65 mm", "50 kPa", "4e4 MPa". Everything inside is SI.
#include <string>
#include <string_view>

namespace interlock {

enum class Dim { None, Length, Stress, Density, Force, Stiffness, LineStiffness, Time, Angle, Velocity, Acceleration,
                 Mass, Area, Rate };

const char* dim_name(Dim d);
const char* si_unit(Dim d);

// Factor that converts a value in `unit` to SI, or throws Error if `unit` is not of dimension d.
double unit_factor(std::string_view unit, Dim d, const std::string& where);

// Parses "<number> [unit]". A bare number is in `default_unit` (empty: SI). Rejects NaN, inf,
// trailing garbage and units of the wrong dimension, naming `where` in the message.
double parse_quantity(std::string_view text, Dim d, std::string_view default_unit,
                      const std::string& where);

// The units parse_quantity accepts, one Markdown table row per dimension (for docs/scene.md).
std::string units_markdown();

} // namespace interlock
