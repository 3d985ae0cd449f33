#pragma once
// Reading a solver run in tests: a time-series column, the last frame's positions, a report figure.
#include "interlock/core/h5.hpp"
#include "interlock/core/run_io.hpp"

#include <catch2/catch.hpp>
#include <sstream>
#include <string>
#include <vector>

inline std::string last_frame(const interlock::H5File& f) {
  const auto groups = interlock::run_frame_groups(f);
  return groups.empty() ? std::string{} : groups.back();
}

inline std::vector<double> last_positions(const std::string& run) {
  const auto f = interlock::H5File::open(run);
  return f.read_f64(last_frame(f) + "/spheres/position");
}

inline size_t name_index(const std::string& names_text, const std::string& name) {
  std::istringstream names(names_text);
  std::string line;
  size_t c = 0;
  while (std::getline(names, line) && line != name)
    ++c;
  return line == name ? c : ~size_t{0};
}

inline std::vector<double> column(const std::string& run, const std::string& name) {
  const auto f = interlock::H5File::open(run);
  size_t cols = 0;
  const auto v = f.read_f64("/series/values", &cols);
  const size_t c = name_index(f.attr_text("/series", "names"), name);
  INFO("series " << name);
  REQUIRE(c < cols);
  std::vector<double> out;
  for (size_t r = 0; r < v.size() / cols; ++r)
    out.push_back(v[r * cols + c]);
  return out;
}

inline bool has_report_value(const std::string& run, const std::string& name) {
  const auto f = interlock::H5File::open(run);
  return name_index(f.attr_text("/report", "names"), name) < f.read_f64("/report/values").size();
}

inline double report_value(const std::string& run, const std::string& name) {
  const auto f = interlock::H5File::open(run);
  const auto v = f.read_f64("/report/values");
  const size_t c = name_index(f.attr_text("/report", "names"), name);
  INFO("report " << name);
  REQUIRE(c < v.size());
  return v[c];
}
