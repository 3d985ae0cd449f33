#pragma once
// The forward model of `postproc diagnose`: the solver run on the scene with a parameter set and
// a curve's test conditions (all as --set overrides), its series interpolated at the measured x.
// A granular scene's response depends on its packing: the model is then the mean over several
// packing seeds, each prepared once per test condition (a saved state, `[run] save_state`) and
// every model run starts from it; the spread over the packings is part of the noise.
// Runs are cached by their overrides (curves of one condition share a run) and run in parallel
// batches (one solver process each).
#include "interlock/postproc/diagnose/measured.hpp"

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace interlock::postproc::diagnose {

using Sets = std::vector<std::string>; // SECTION.KEY=VALUE

struct Prediction {
  std::vector<std::vector<double>> y;   // per curve, at its x (SI); empty when a run failed
  std::vector<std::vector<double>> var; // per curve and point: variance of the packing mean (0: one packing)
  bool ok = true;
};

struct Packings {
  int count = 1;                         // packing seeds the model is averaged over
  int first_seed = 1;                    // seeds first_seed .. first_seed + count - 1
  std::string seed_key = "protocol.seed"; // the scene key that places the particles
  std::string prepare_after;             // a stage: prepare each packing once per condition ("": every run prepares)
  std::string states_dir;                // keep the prepared states here and reuse them ("": the work folder)
};

class ForwardModel {
public:
  ForwardModel(std::string solver, std::string scene, std::string x_series, std::string y_series,
               std::string work_dir, int jobs, Packings packings = {});
  // Before any prediction: the series every curve needs, and the prepared packings (each
  // distinct condition set of `curves` x each seed, prepared with `sets`). Throws naming the
  // preparation that failed and its first error line.
  void setup(const Sets& sets, const std::vector<Measured>& curves);
  // All curves for one parameter set (each curve's conditions added).
  Prediction predict(const Sets& params, const std::vector<Measured>& curves);
  // Several parameter sets at once, `jobs` solver processes at a time.
  std::vector<Prediction> predict_batch(const std::vector<Sets>& params, const std::vector<Measured>& curves);
  long runs() const { return runs_; }
  long failures() const { return failures_; }
  const Packings& packings() const { return pk_; }

private:
  using Columns = std::map<std::string, std::vector<double>>; // empty: the run failed
  const Columns& run(const Sets& all);
  Sets specimen(int k, const Sets& conditions) const;
  std::string solver_, scene_, xs_, ys_, dir_;
  int jobs_;
  Packings pk_;
  std::vector<std::string> names_;             // the series kept from each run
  std::map<std::string, std::string> states_; // conditions + seed -> prepared state
  std::map<std::string, Columns> cache_;
  std::mutex mu_;
  long runs_ = 0, failures_ = 0, serial_ = 0;
};

// The solver next to this postproc (build tree, install prefix), else `solver` on PATH.
std::string default_solver();

} // namespace interlock::postproc::diagnose
