#include "interlock/postproc/diagnose/library.hpp"

#include "interlock/core/error.hpp"
#include "interlock/solver/effects.hpp"

#include <algorithm>
#include <map>

namespace interlock::postproc::diagnose {
namespace {
// Probe values (in the order of the row's parameters): a mild dose of each effect, spread over
// the onsets or strengths a grid or aggregate test can reach.
const std::map<std::string, std::vector<std::vector<double>>>& probe_table() {
  static const std::map<std::string, std::vector<std::vector<double>>> t = {
      {"bond_softening", {{0.7, 0.004}, {0.7, 0.01}, {0.7, 0.02}, {0.7, 0.04}}},
      {"bond_breakage", {{0.01}, {0.02}, {0.04}, {0.08}}},
      {"bond_viscosity", {{0.002}, {0.01}}},
      {"bond_prestrain", {{0.002}}},
      {"rolling_resistance", {{0.1}}},
      {"grid_friction", {{1.5}}},
      {"wall_friction", {{0.3}}},
  };
  return t;
}
} // namespace

std::vector<Candidate> candidates(const std::vector<std::string>& only) {
  for (const auto& n : only)
    solver::find_effect(n, "--candidates");
  std::vector<Candidate> out;
  for (const auto& row : solver::effects()) {
    if (!only.empty() && std::find(only.begin(), only.end(), row.name) == only.end())
      continue;
    Candidate c;
    c.name = row.name;
    c.doc = row.doc;
    for (const auto& p : row.params) {
      FitParam f;
      f.key = std::string("effects.") + p.key;
      f.lo = p.lo;
      f.hi = p.hi;
      f.null_value = f.start = p.null_value;
      c.params.push_back(f);
    }
    c.two_sided = row.params[0].lo < row.params[0].null_value && row.params[0].null_value < row.params[0].hi;
    const auto it = probe_table().find(row.name);
    if (it == probe_table().end())
      throw Error(std::string("internal: no probe values for effect ") + row.name);
    c.probes = it->second;
    c.scan = c.name == "bond_softening" ? 1 : 0; // the onset, not the modulus fraction
    out.push_back(c);
  }
  return out;
}

} // namespace interlock::postproc::diagnose
