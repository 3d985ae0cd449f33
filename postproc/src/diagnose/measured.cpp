#include "interlock/postproc/diagnose/measured.hpp"

#include "interlock/core/error.hpp"
#include "interlock/core/units.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace interlock::postproc::diagnose {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// "force [kN/m]" -> name "force", factor to SI.
double unit_of(const std::string& header, std::string& name, std::string& unit, const std::string& where) {
  const auto open = header.rfind('['), close = header.rfind(']');
  if (open == std::string::npos || close != header.size() - 1)
    fail(where, "column", header, "name its unit in brackets, e.g. 'force [kN/m]' or 'strain [-]'");
  name = trim(header.substr(0, open));
  const std::string u = trim(header.substr(open + 1, close - open - 1));
  unit = u.empty() ? "-" : u;
  if (name.empty())
    fail(where, "column", header, "has no name");
  if (u == "-" || u.empty())
    return 1;
  if (u == "%")
    return 0.01;
  for (Dim d : {Dim::Length, Dim::Stress, Dim::Force, Dim::Stiffness, Dim::Time, Dim::Density, Dim::Angle, Dim::Velocity})
    try {
      return unit_factor(u, d, where);
    } catch (const Error&) {
    }
  fail(where, "column", header, "unknown unit '" + u + "'");
}

} // namespace

Measured read_measured(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    fail(path, "cannot open measured curve");
  Measured m;
  m.path = path;
  std::string line;
  int ln = 0;
  double fx = 1, fy = 1;
  size_t ncol = 0;
  while (std::getline(in, line)) {
    ++ln;
    const std::string where = fmt::format("{} line {}", path, ln);
    line = trim(line);
    if (line.empty())
      continue;
    if (line[0] == '#') {
      const std::string c = trim(line.substr(1));
      auto value = [&](const char* tag) { return trim(c.substr(std::string(tag).size())); };
      if (c.rfind("condition:", 0) == 0) {
        const std::string v = value("condition:");
        if (v.find('=') == std::string::npos || v.find('.') == std::string::npos)
          fail(where, "condition", v, "expected SECTION.KEY=VALUE");
        m.conditions.push_back(v);
      } else if (c.rfind("series:", 0) == 0) {
        std::istringstream ss(value("series:"));
        std::string tok;
        while (ss >> tok) {
          if (tok.rfind("x=", 0) == 0)
            m.x_series = tok.substr(2);
          else if (tok.rfind("y=", 0) == 0)
            m.y_series = tok.substr(2);
          else
            fail(where, "series", tok, "expected x=NAME or y=NAME");
        }
      } else if (c.rfind("x-noise:", 0) == 0) {
        const std::string v = value("x-noise:");
        char* end = nullptr;
        const double r = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != 0 || !(r >= 0) || !std::isfinite(r))
          fail(where, "x-noise", v, "expected a non-negative number in the x column's unit");
        m.x_noise = r; // scaled to SI once the header gives the unit
      } else if (c.rfind("noise:", 0) == 0) {
        const std::string v = value("noise:");
        const bool pct = !v.empty() && v.back() == '%';
        char* end = nullptr;
        const std::string num = trim(pct ? v.substr(0, v.size() - 1) : v);
        const double r = std::strtod(num.c_str(), &end);
        if (num.empty() || *end != 0 || !(r > 0) || !std::isfinite(r))
          fail(where, "noise", v, "expected a positive relative uncertainty, e.g. '2 %' or 0.02");
        m.noise_rel = pct ? r / 100 : r;
      }
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      cells.push_back(trim(cell));
    if (line.back() == ',')
      cells.push_back("");
    if (ncol == 0) { // the header
      if (cells.size() < 2)
        fail(where, "header", line, "needs an x column and at least one y column");
      fx = m.x_factor = unit_of(cells[0], m.x_name, m.x_unit, where);
      for (size_t k = 1; k < cells.size(); ++k) {
        std::string n;
        fy = m.y_factor = unit_of(cells[k], n, m.y_unit, where);
        if (k > 1 && n != m.y_name)
          fail(where, "column", cells[k], "y columns are replicates of one quantity ('" + m.y_name + "'): one file per quantity");
        m.y_name = n;
      }
      ncol = cells.size();
      continue;
    }
    if (cells.size() != ncol)
      fail(where, "row", line, fmt::format("has {} cells, the header {}", cells.size(), ncol));
    auto number = [&](const std::string& c) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (c.empty() || *end != 0 || !std::isfinite(v))
        fail(where, "value", c, "not a finite number");
      return v;
    };
    const double x = fx * number(cells[0]);
    if (!m.x.empty() && !(x > m.x.back()))
      fail(where, m.x_name, cells[0], "x must increase down the file");
    std::vector<double> ys;
    for (size_t k = 1; k < ncol; ++k)
      if (!cells[k].empty())
        ys.push_back(fy * number(cells[k]));
    if (ys.empty())
      fail(where, "row", line, "has no y value");
    m.x.push_back(x);
    m.y.push_back(ys);
  }
  if (ncol == 0)
    fail(path, "no header line");
  m.x_noise *= fx;
  if (m.x.size() < 3)
    fail(path, "points", std::to_string(m.x.size()), "a curve needs at least 3 points");
  return m;
}

std::vector<double> mean_values(const Measured& m) {
  std::vector<double> v;
  for (const auto& ys : m.y) {
    double s = 0;
    for (double y : ys)
      s += y;
    v.push_back(s / static_cast<double>(ys.size()));
  }
  return v;
}

Noise estimate_noise(const Measured& m) {
  Noise n;
  const auto mean = mean_values(m);
  size_t reps = 0;
  for (const auto& ys : m.y)
    reps = std::max(reps, ys.size());
  n.replicates = static_cast<int>(reps);
  auto slope = [&](size_t i) { // the steeper side's |dy/dx| of the means
    double s = 0;
    if (i > 0)
      s = std::abs((mean[i] - mean[i - 1]) / (m.x[i] - m.x[i - 1]));
    if (i + 1 < mean.size())
      s = std::max(s, std::abs((mean[i + 1] - mean[i]) / (m.x[i + 1] - m.x[i])));
    return s;
  };
  double ymax = 0;
  for (double v : mean)
    ymax = std::max(ymax, std::abs(v));
  if (!(ymax > 0))
    fail(m.path, m.y_name, "0", "every value is zero: nothing to fit");
  if (reps >= 2) {
    // Sample standard deviations against |mean|: least squares s = a + b |y|, a >= 1e-3 ymax,
    // the x uncertainty's share taken out first; points more than 4 x off the line (a
    // replicate on the far side of a rupture) dropped in a second pass.
    std::vector<double> X, S;
    for (size_t i = 0; i < m.y.size(); ++i) {
      if (m.y[i].size() < 2)
        continue;
      double ss = 0;
      for (double y : m.y[i])
        ss += (y - mean[i]) * (y - mean[i]);
      const double s2 = ss / static_cast<double>(m.y[i].size() - 1), sx = slope(i) * m.x_noise;
      X.push_back(std::abs(mean[i]));
      S.push_back(std::sqrt(std::max(s2 - sx * sx, 0.1 * s2)));
    }
    // Three passes: ordinary least squares, then weighted by 1 / sigma^2 of the line (the spread
    // of a sample SD grows with sigma), outliers dropped.
    for (int pass = 0; pass < 3; ++pass) {
      double N = 0, sx = 0, ss = 0, sxx = 0, sxs = 0;
      for (size_t i = 0; i < X.size(); ++i) {
        const double pred = n.a + n.b * X[i];
        if (pass > 0 && S[i] > 4 * pred)
          continue;
        const double w = pass == 0 ? 1.0 : 1.0 / (pred * pred);
        N += w, sx += w * X[i], ss += w * S[i], sxx += w * X[i] * X[i], sxs += w * X[i] * S[i];
      }
      const double det = N * sxx - sx * sx;
      n.b = det > 0 ? std::max(0.0, (N * sxs - sx * ss) / det) : 0;
      n.a = std::max((ss - n.b * sx) / N, 1e-3 * ymax);
    }
    // The mean of the sample SD of k normal values is c4(k) sigma: unbias for the replicate count.
    const double k = static_cast<double>(reps);
    const double c4 = std::sqrt(2 / (k - 1)) * std::exp(std::lgamma(k / 2) - std::lgamma((k - 1) / 2));
    n.a /= c4, n.b /= c4;
    n.source = "replicates";
    // Lag-1 correlation of the standardised deviations from the mean, pooled over replicates.
    double num = 0, den = 0;
    for (size_t i = 0; i < m.y.size(); ++i) {
      const double si = n.a + n.b * std::abs(mean[i]);
      for (size_t r = 0; r < m.y[i].size(); ++r) {
        const double d = (m.y[i][r] - mean[i]) / si;
        den += d * d;
        if (i + 1 < m.y.size() && r < m.y[i + 1].size())
          num += d * (m.y[i + 1][r] - mean[i + 1]) / (n.a + n.b * std::abs(mean[i + 1]));
      }
    }
    n.rho = den > 0 ? std::clamp(num / den, 0.0, 0.95) : 0;
  } else {
    n.b = m.noise_rel > 0 ? m.noise_rel : 0.02;
    n.a = 1e-3 * ymax;
    n.source = m.noise_rel > 0 ? "stated" : "assumed (2 %: no replicates and no '# noise:' line)";
  }
  for (size_t i = 0; i < m.y.size(); ++i) {
    const double sy = n.a + n.b * std::abs(mean[i]), sx = slope(i) * m.x_noise;
    n.sigma_mean.push_back(std::sqrt(sy * sy + sx * sx) / std::sqrt(static_cast<double>(m.y[i].size())));
  }
  return n;
}

std::vector<double> whiten(const std::vector<double>& model, const Measured& m, const Noise& n) {
  const auto mean = mean_values(m);
  std::vector<double> z(model.size()), w(model.size());
  for (size_t i = 0; i < model.size(); ++i)
    z[i] = (model[i] - mean[i]) / n.sigma_mean[i];
  const double c = std::sqrt(1 - n.rho * n.rho);
  for (size_t i = 0; i < z.size(); ++i)
    w[i] = i == 0 ? z[0] : (z[i] - n.rho * z[i - 1]) / c;
  return w;
}

Curve make_curve(Measured m, bool holdout) {
  m.holdout = holdout;
  Curve c;
  c.n = estimate_noise(m);
  c.mean = mean_values(m);
  c.m = std::move(m);
  return c;
}

void add_model_spread(Noise& n, const std::vector<double>& var) {
  if (var.size() != n.sigma_mean.size())
    return;
  std::vector<double> sd;
  for (size_t i = 0; i < var.size(); ++i) {
    n.sigma_mean[i] = std::sqrt(n.sigma_mean[i] * n.sigma_mean[i] + var[i]);
    sd.push_back(std::sqrt(var[i]));
  }
  std::nth_element(sd.begin(), sd.begin() + static_cast<long>(sd.size() / 2), sd.end());
  n.model_sd = sd.empty() ? 0 : sd[sd.size() / 2];
}

} // namespace interlock::postproc::diagnose
