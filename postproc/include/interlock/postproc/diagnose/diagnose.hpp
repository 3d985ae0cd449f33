#pragma once
// postproc diagnose (docs/diagnose.md): calibrate a scene to measured curves, localise where
// simulation and data disagree, name the missing effect from the candidate library (or say
// "indistinguishable" / "unattributed" / that nothing is missing), add it, refit, and report the
// gap before and after.
#include "interlock/postproc/diagnose/fit.hpp"
#include "interlock/postproc/diagnose/forward.hpp"
#include "interlock/postproc/diagnose/measured.hpp"

#include <string>
#include <vector>

namespace interlock::postproc::diagnose {

struct DiagnoseOptions {
  std::string scene, out_dir = "diagnose", solver, x_series = "tension.strain", y_series = "tension.force_per_m";
  std::vector<std::string> measured, holdout, fit, candidates, sets;
  int jobs = 2, perms = 999, top = 3, max_evals = 40;
  double alpha = 0.01;           // family-wise level of the localisation
  Packings packings;             // granular scenes: the model averaged over packing seeds
  bool quiet = false, plots = true;
};

// "KEY=LO:HI[:START]" -> a fit parameter; throws naming the text.
FitParam parse_fit_param(const std::string& text);

struct Verdict {
  std::string kind;                // none, named, indistinguishable, unattributed
  std::vector<std::string> effects; // the named (or indistinguishable) effects
};

// Runs the workflow; writes report.md, verdict.csv, candidates.csv, parameters.csv,
// curves-*.csv and diagnose-*.png into out_dir (appending each to `written`).
Verdict run_diagnose(const DiagnoseOptions& o, std::vector<std::string>& written);

} // namespace interlock::postproc::diagnose
