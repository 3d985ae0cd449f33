#include "interlock/postproc/diagnose/stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace interlock::postproc::diagnose {
namespace {
Window best_window(const std::vector<double>& w) {
  std::vector<double> cum(w.size() + 1, 0);
  for (size_t i = 0; i < w.size(); ++i)
    cum[i + 1] = cum[i] + w[i];
  Window best;
  for (size_t a = 0; a < w.size(); ++a)
    for (size_t b = a + 2; b < w.size(); ++b) {
      const double s = cum[b + 1] - cum[a], t = std::abs(s) / std::sqrt(static_cast<double>(b - a + 1));
      if (t > best.stat)
        best = {a, b, t, s > 0 ? 1 : -1, 1};
    }
  return best;
}
} // namespace

Window scan(const std::vector<double>& w, int perms, std::uint64_t seed) {
  Window best = best_window(w);
  if (w.size() < 3)
    return best;
  std::mt19937_64 rng(seed);
  std::vector<double> v = w;
  int above = 0;
  for (int k = 0; k < perms; ++k) {
    std::shuffle(v.begin(), v.end(), rng);
    above += best_window(v).stat >= best.stat;
  }
  best.p = (1.0 + above) / (1.0 + perms);
  return best;
}

std::vector<double> holm(const std::vector<double>& p) {
  std::vector<size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> out(p.size());
  double run = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    run = std::max(run, std::min(1.0, static_cast<double>(p.size() - k) * p[order[k]]));
    out[order[k]] = run;
  }
  return out;
}

double score(const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const Eigen::VectorXd& s, bool two_sided) {
  Eigen::VectorXd sp = s;
  if (J.cols() > 0)
    sp = s - J * J.colPivHouseholderQr().solve(s);
  const double n2 = sp.squaredNorm();
  if (!(n2 > 1e-12 * std::max(1.0, s.squaredNorm())))
    return 0; // nothing left once the baseline's sensitivities are taken out
  const double proj = -r.dot(sp); // the step c = -r.sp / |sp|^2 reduces |r + c sp|
  if (!two_sided && proj < 0)
    return 0;
  return proj * proj / n2;
}

double chi2_dof_limit(int dof) {
  const double k = std::max(1, dof), h = 2.0 / (9.0 * k);
  return std::pow(1 - h + 3 * std::sqrt(h), 3);
}

} // namespace interlock::postproc::diagnose
