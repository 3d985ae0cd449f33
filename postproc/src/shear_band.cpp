#include "interlock/postproc/shear_band.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace interlock::postproc {
namespace {

// Natural cubic spline through (x, y): second derivatives m.
std::vector<double> spline_m(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  std::vector<double> m(n, 0), c(n, 0), d(n, 0);
  for (size_t i = 1; i + 1 < n; ++i) {
    const double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    const double a = h0, b = 2 * (h0 + h1), cc = h1;
    const double r = 6 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
    const double den = b - a * c[i - 1];
    c[i] = cc / den;
    d[i] = (r - a * d[i - 1]) / den;
  }
  for (size_t i = n - 2; i >= 1; --i) {
    m[i] = d[i] - c[i] * m[i + 1];
    if (i == 1)
      break;
  }
  return m;
}

} // namespace

BandResult shear_band(const BandInput& in, double grid_z, double bin, double threshold,
                      double s, const std::string& unit) {
  if (in.z.empty())
    fail("shear-band", "no particles in the frame");
  if (!(bin > 0))
    fail("command line", "--bin", fmt::format("{:g}", bin), "must be positive");
  const double zmin = *std::min_element(in.z.begin(), in.z.end());
  const double zmax = *std::max_element(in.z.begin(), in.z.end());
  const int nb = std::max(1, static_cast<int>(std::ceil((zmax - zmin) / bin)));
  std::vector<double> sum(nb, 0), cnt(nb, 0);
  for (size_t k = 0; k < in.z.size(); ++k) {
    const int b = std::min(nb - 1, static_cast<int>((in.z[k] - zmin) / bin));
    sum[b] += in.dx[k];
    cnt[b] += 1;
  }
  BandResult r;
  r.unit = unit;
  for (int b = 0; b < nb; ++b)
    if (cnt[b] > 0) {
      r.z_bin.push_back((zmin + (b + 0.5) * bin) / s);
      r.profile.push_back(sum[b] / cnt[b] / s);
    }
  if (r.z_bin.size() < 4)
    fail("shear-band", "--bin", fmt::format("{:g} m", bin), "fewer than 4 filled slices: use thinner slices");
  const auto m = spline_m(r.z_bin, r.profile);
  const auto& x = r.z_bin;
  const auto& y = r.profile;
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    const double h = x[i + 1] - x[i];
    for (int k = 0; k < 20; ++k) {
      const double t = (k + 0.5) / 20 * h;
      const double A = (x[i + 1] - (x[i] + t)) / h, B = t / h;
      const double d1 = (y[i + 1] - y[i]) / h - (3 * A * A - 1) / 6 * h * m[i] + (3 * B * B - 1) / 6 * h * m[i + 1];
      const double d2 = A * m[i] + B * m[i + 1];
      r.z_fine.push_back(x[i] + t);
      r.curvature.push_back(std::abs(d2) / std::pow(1 + d1 * d1, 1.5));
    }
  }
  r.grid_z = grid_z / s;
  // Edges: on each side of the grid, the outermost stretch where the curvature reaches the
  // threshold; the edge is where the curvature peaks inside it (a sharp edge lifts the spline's
  // curvature above the threshold for about a slice either side of it).
  bool up = false, lo = false;
  {
    double best = -1;
    bool in_run = false;
    for (size_t k = r.z_fine.size(); k-- > 0;) { // from the top down to the grid
      if (r.z_fine[k] <= r.grid_z)
        break;
      const bool above = r.curvature[k] >= threshold;
      if (above && (!up || in_run)) {
        if (r.curvature[k] > best) {
          best = r.curvature[k];
          r.upper = r.z_fine[k];
        }
        up = in_run = true;
      } else if (!above && in_run) {
        break;
      }
    }
    best = -1;
    in_run = false;
    for (size_t k = 0; k < r.z_fine.size(); ++k) { // from the bottom up to the grid
      if (r.z_fine[k] >= r.grid_z)
        break;
      const bool above = r.curvature[k] >= threshold;
      if (above && (!lo || in_run)) {
        if (r.curvature[k] > best) {
          best = r.curvature[k];
          r.lower = r.z_fine[k];
        }
        lo = in_run = true;
      } else if (!above && in_run) {
        break;
      }
    }
  }
  if (!up || !lo)
    fail("shear-band", "--threshold", fmt::format("{:g} 1/{}", threshold, unit),
         std::string("the curvature never reaches it ") + (!up ? "above" : "below") +
             " the grid: no band edge (lower the threshold or check the frame)");
  r.thickness = r.upper - r.lower;
  r.upper_part = r.upper - r.grid_z;
  r.lower_part = r.grid_z - r.lower;
  return r;
}

} // namespace interlock::postproc
