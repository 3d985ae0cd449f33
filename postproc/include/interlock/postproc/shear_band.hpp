#pragma once
// Shear band thickness (Jing et al. 2018, as in seeds 000 and 001): mean displacement along
// the shear direction in horizontal slices against height, a natural cubic spline through it,
// curvature kappa = |f''| / (1 + f'^2)^(3/2), and the band edges: on each side of the grid, the
// outermost stretch where kappa reaches the threshold, the edge at its curvature peak. Lengths in `unit` (mm by default, as the seeds plot
// them), so kappa and the threshold are in 1/unit.
#include <string>
#include <vector>

namespace interlock::postproc {

struct BandInput {
  std::vector<double> z, dx; // height and displacement along the shear direction, m
};

struct BandResult {
  std::vector<double> z_bin, profile;        // bin centres, mean displacement (unit)
  std::vector<double> z_fine, curvature;     // spline curvature (1/unit)
  double grid_z = 0, upper = 0, lower = 0;   // edges (unit)
  double thickness = 0, upper_part = 0, lower_part = 0; // unit
  std::string unit;
};

// unit_scale: metres per unit (1e-3 for mm). Throws Error when a side has no crossing.
BandResult shear_band(const BandInput& in, double grid_z, double bin, double threshold,
                      double unit_scale, const std::string& unit);

} // namespace interlock::postproc
