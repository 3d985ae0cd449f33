#pragma once
// The candidate effects as the diagnose workflow sees them: the solver's effect rows
// (solver/effects.hpp) with their declared parameters as fit parameters, and the probe values at
// which each one's sensitivity is taken for the score test (several where the effect is a
// threshold: an onset strain, a strength).
#include "interlock/postproc/diagnose/fit.hpp"

#include <string>
#include <vector>

namespace interlock::postproc::diagnose {

struct Candidate {
  std::string name, doc;
  std::vector<FitParam> params;              // keys "effects.KEY"; start = null
  std::vector<std::vector<double>> probes;   // values of params, one vector per probe
  bool two_sided = false;                    // the switch may move either way from its null
  size_t scan = 0;                           // the parameter the refit scans first (a threshold)
};

// Every effect of the solver's registry, or those named in `only` (throws on an unknown name).
std::vector<Candidate> candidates(const std::vector<std::string>& only = {});

} // namespace interlock::postproc::diagnose
