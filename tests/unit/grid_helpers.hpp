#pragma once
#include "interlock/gridgen/grid_spec.hpp"

#include <string>
#include <utility>
#include <vector>

inline interlock::gridgen::GridSpec
spec_with(const std::vector<std::pair<std::string, std::string>>& kv,
          const std::string& preset = "") {
  interlock::ParamSet p;
  interlock::gridgen::declare_grid_params(p);
  if (!preset.empty())
    interlock::gridgen::apply_preset(p, preset);
  for (const auto& [k, v] : kv)
    p.set(k, v, "test");
  return interlock::gridgen::grid_spec(p);
}
