#pragma once
// The forward model of `postproc diagnose`: the solver run on the scene with a parameter set and
// a curve's test conditions (all as --set overrides), its series interpolated at the measured x.
// Runs are cached by their overrides and run in parallel batches (one solver process each).
#include "interlock/postproc/diagnose/measured.hpp"

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace interlock::postproc::diagnose {

using Sets = std::vector<std::string>; // SECTION.KEY=VALUE

struct Prediction {
  std::vector<std::vector<double>> y; // per curve, at its x (SI); empty when the run failed
  bool ok = true;
};

class ForwardModel {
public:
  ForwardModel(std::string solver, std::string scene, std::string x_series, std::string y_series,
               std::string work_dir, int jobs);
  // All curves for one parameter set (each curve's conditions added).
  Prediction predict(const Sets& params, const std::vector<Measured>& curves);
  // Several parameter sets at once, `jobs` solver processes at a time.
  std::vector<Prediction> predict_batch(const std::vector<Sets>& params, const std::vector<Measured>& curves);
  long runs() const { return runs_; }
  long failures() const { return failures_; }

private:
  std::vector<double> run_one(const Sets& sets, const Measured& c);
  std::string solver_, scene_, xs_, ys_, dir_;
  int jobs_;
  std::map<std::string, std::vector<double>> cache_;
  std::mutex mu_;
  long runs_ = 0, failures_ = 0, serial_ = 0;
};

// The solver next to this postproc (build tree, install prefix), else `solver` on PATH.
std::string default_solver();

} // namespace interlock::postproc::diagnose
