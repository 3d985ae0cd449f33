#pragma once
// The statistics of `postproc diagnose`: where residuals disagree (a scan for the window of
// whitened residuals with the largest standardised sum, judged against permutations of the same
// residuals, Holm's correction over curves), how much of a residual an effect's sensitivity can
// explain once the baseline parameters' sensitivities are projected out (a score test), and a
// goodness-of-fit bound.
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace interlock::postproc::diagnose {

struct Window {
  size_t a = 0, b = 0; // points a..b inclusive
  double stat = 0;     // |sum| / sqrt(b - a + 1)
  int sign = 0;        // of the sum: +1 model above the data
  double p = 1;        // permutation p-value
  double p_adjusted = 1; // Holm over the curves scanned together
};
// The window with the largest |sum of w| / sqrt(length) (length >= 3), and its p-value against
// `perms` random orders of the same residuals (fixed seed: reproducible). Shuffled residuals
// carry no order, so a structureless residual is not flagged whatever its size.
Window scan(const std::vector<double>& w, int perms, std::uint64_t seed);

// Holm's step-down adjustment of p-values.
std::vector<double> holm(const std::vector<double>& p);

// Chi-square reduction available along sensitivity s once the columns of J are projected out,
// (r' s_perp)^2 / |s_perp|^2, with r the whitened residual (model - data). One-sided: only a
// step of the probe's own sign counts (c > 0 moves the model by +c s_perp towards the data).
double score(const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const Eigen::VectorXd& s, bool two_sided);

// Upper limit of chi2/dof for a fit consistent with its noise (Wilson-Hilferty, about 3 sigma).
double chi2_dof_limit(int dof);

} // namespace interlock::postproc::diagnose
