#include "interlock/postproc/diagnose/fit.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

namespace interlock::postproc::diagnose {

double FitParam::to_unit(double x) const {
  const double u = log() ? std::log(x / lo) / std::log(hi / lo) : (x - lo) / (hi - lo);
  return std::clamp(u, 0.0, 1.0);
}
double FitParam::from_unit(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  return log() ? lo * std::pow(hi / lo, u) : lo + u * (hi - lo);
}

Eigen::MatrixXd jacobian(const std::vector<FitParam>& params, const std::vector<double>& value,
                         const Eigen::VectorXd& r0, const Residuals& model) {
  std::vector<std::vector<double>> pts;
  std::vector<double> h;
  for (size_t k = 0; k < params.size(); ++k) {
    // A 3 % step of the value (1 % of the range near zero), turned back at the upper bound.
    const FitParam& p = params[k];
    double step = std::abs(value[k]) > 0.01 * (p.hi - p.lo) ? 0.03 * std::abs(value[k]) : 0.01 * (p.hi - p.lo);
    if (value[k] + step > p.hi)
      step = -step;
    auto v = value;
    v[k] = std::clamp(value[k] + step, p.lo, p.hi);
    h.push_back(v[k] - value[k]);
    pts.push_back(v);
  }
  const auto r = model(pts);
  Eigen::MatrixXd J(r0.size(), static_cast<Eigen::Index>(params.size()));
  for (size_t k = 0; k < params.size(); ++k)
    J.col(static_cast<Eigen::Index>(k)) = r[k].size() == r0.size() && h[k] != 0
                                              ? Eigen::VectorXd((r[k] - r0) / h[k])
                                              : Eigen::VectorXd::Zero(r0.size());
  return J;
}

FitResult evaluate_at(const std::vector<FitParam>& params, const std::vector<double>& value, const Residuals& model) {
  FitResult res;
  res.value = value;
  const auto r = model({res.value});
  if (r[0].size() == 0)
    throw Error("diagnose: the model failed at the fitted parameters");
  res.residual = r[0];
  res.chi2 = res.residual.squaredNorm();
  res.jacobian = jacobian(params, res.value, res.residual, model);
  const Eigen::MatrixXd JtJ = res.jacobian.transpose() * res.jacobian;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
  res.se.assign(params.size(), HUGE_VAL);
  if (lu.isInvertible()) {
    const Eigen::MatrixXd cov = lu.inverse();
    for (size_t k = 0; k < params.size(); ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      res.se[k] = cov(kk, kk) > 0 ? std::sqrt(cov(kk, kk)) : HUGE_VAL;
    }
  }
  return res;
}

FitResult fit(const std::vector<FitParam>& params, const Residuals& model, int max_evals, double initial_step) {
  const unsigned n = static_cast<unsigned>(params.size());
  FitResult res;
  std::vector<double> u0(n);
  for (unsigned k = 0; k < n; ++k)
    u0[k] = params[k].to_unit(params[k].start);
  auto values = [&](const std::vector<double>& u) {
    std::vector<double> v(n);
    for (unsigned k = 0; k < n; ++k)
      v[k] = params[k].from_unit(u[k]);
    return v;
  };
  double best = HUGE_VAL;
  std::vector<double> best_u = u0;
  auto f = [&](const std::vector<double>& u) {
    ++res.evals;
    const auto r = model({values(u)});
    const double c = r[0].size() > 0 ? r[0].squaredNorm() : 1e30;
    if (c < best)
      best = c, best_u = u;
    return c;
  };
  // BOBYQA needs two or more variables; one runs on NLopt's bounded Nelder-Mead (Subplex for 1-D).
  nlopt::opt opt(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_initial_step(std::vector<double>(n, initial_step));
  opt.set_xtol_abs(1e-3);
  opt.set_ftol_abs(1e-3);
  opt.set_maxeval(max_evals);
  using Fn = decltype(f);
  struct Ctx {
    Fn* fn;
    unsigned n;
  } ctx{&f, n};
  opt.set_min_objective(
      [](unsigned nn, const double* x, double*, void* data) {
        auto* c = static_cast<Ctx*>(data);
        return (*c->fn)(std::vector<double>(x, x + nn));
      },
      &ctx);
  std::vector<double> u = u0;
  double minf = 0;
  try {
    opt.optimize(u, minf);
  } catch (const std::exception&) {
    // NLopt's roundoff or maxeval stops: the best point seen stands.
  }
  FitResult out = evaluate_at(params, values(best_u), model);
  out.evals = res.evals + 1;
  return out;
}

} // namespace interlock::postproc::diagnose
