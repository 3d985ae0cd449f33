#pragma once
// What `postproc diagnose` found, and its files: report.md (for people), verdict.csv (key,value
// for scripts and tests), candidates.csv (the full ranking), parameters.csv (baseline and
// improved, with standard errors), curves-NAME.csv and diagnose-NAME.png (measured with its
// uncertainty, baseline and improved model, the flagged region shaded) per curve.
#include "interlock/postproc/diagnose/diagnose.hpp"
#include "interlock/postproc/diagnose/forward.hpp"
#include "interlock/postproc/diagnose/library.hpp"
#include "interlock/postproc/diagnose/stats.hpp"

namespace interlock::postproc::diagnose {

struct Outcome {
  Candidate cand;
  std::vector<FitParam> ps;       // baseline parameters, then the effect's
  std::vector<double> start;
  double score = 0;               // chi2 reduction along its projected sensitivity
  bool applicable = true;         // false: every probe run failed (the effect cannot act in this scene)
  bool fitted = false, clear = false, supported = false, consistent = false;
  FitResult fr;
  double lr = 0, bic = 0, held_chi2 = 0;
  int dof = 0;
  Prediction pred, held_pred;
  std::vector<Window> windows;    // re-localisation after the refit
  double evidence() const { return bic + held_chi2; }
};

struct Report {
  const DiagnoseOptions* options = nullptr;
  const std::vector<Curve>* in = nullptr;
  const std::vector<Curve>* held = nullptr;
  std::vector<FitParam> base_ps;
  FitResult base;
  double base_bic = 0, base_held_chi2 = 0, limit = 0;
  Prediction base_pred, base_held;
  std::vector<Window> windows;
  std::vector<Outcome> outcomes;  // ranked by score
  const Outcome* improved = nullptr; // the model the "after" figures show
  const Outcome* partial = nullptr;  // unattributed: the best partial explanation
  Verdict verdict;
  long runs = 0, failures = 0;
};

void write_report(const Report& r, std::vector<std::string>& written);

} // namespace interlock::postproc::diagnose
