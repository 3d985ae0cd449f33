#pragma once
// Bounded weighted least squares for `postproc diagnose`: BOBYQA (NLopt, derivative-free: a DEM
// response is too rough for finite differences inside the optimiser) on chi2 in a box scaled to
// [0, 1] (log scale for positive ranges wider than a decade), then the covariance from a
// finite-difference Jacobian of the whitened residuals at the optimum.
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

namespace interlock::postproc::diagnose {

struct FitParam {
  std::string key; // SECTION.KEY of the scene
  double lo = 0, hi = 1, start = 0;
  double null_value = 0; // effects: the value that switches them off (baseline parameters: unused)
  bool log() const { return lo > 0 && hi / lo > 10; }
  double to_unit(double x) const;
  double from_unit(double u) const;
};

// Whitened residuals (model - data) of every in-sample point for parameter values; empty when
// the model failed there.
using Residuals = std::function<std::vector<Eigen::VectorXd>(const std::vector<std::vector<double>>& values)>;

struct FitResult {
  std::vector<double> value, se;
  Eigen::VectorXd residual; // whitened, at the optimum
  Eigen::MatrixXd jacobian; // whitened residual per parameter (SI units of each parameter)
  double chi2 = 0;
  int evals = 0;
};

// Minimises |r|^2 from `start` (its values replace each param's start), with at most `max_evals`
// model runs (initial_step: of the unit box), then the Jacobian (one batch of len(params) runs) and standard errors.
FitResult fit(const std::vector<FitParam>& params, const Residuals& model, int max_evals, double initial_step = 0.08);

// The residual, chi2, Jacobian and standard errors at `value` (no optimisation).
FitResult evaluate_at(const std::vector<FitParam>& params, const std::vector<double>& value, const Residuals& model);

// Jacobian of the whitened residuals at `value` by forward differences (a 3 % step of each
// value, 1 % of its range near zero), one batch of runs; columns in SI units of each parameter.
Eigen::MatrixXd jacobian(const std::vector<FitParam>& params, const std::vector<double>& value,
                         const Eigen::VectorXd& r0, const Residuals& model);

} // namespace interlock::postproc::diagnose
