#pragma once
// Measured curves for `postproc diagnose` (docs/formats.md "Measured curves"): CSV with a header
// naming each column and its unit, one x column and one or more y columns of one quantity
// (repeated y columns are replicates), optional '#' lines: "# condition: SECTION.KEY=VALUE"
// (the test conditions, passed to the solver), "# series: x=NAME y=NAME" (the run.h5 series the
// columns correspond to), "# noise: 2 %" (per-point uncertainty when there are no replicates),
// "# x-noise: 1e-4" (the uncertainty of each x, in the x column's unit: an extensometer's).
#include <string>
#include <vector>

namespace interlock::postproc::diagnose {

struct Measured {
  std::string path, x_name, y_name;        // column names without units
  std::string x_unit, y_unit;              // as in the header ("-", "kN/m")
  double x_factor = 1, y_factor = 1;       // to SI
  std::string x_series, y_series;          // run.h5 series ("" = the command line's)
  std::vector<std::string> conditions;     // SECTION.KEY=VALUE
  std::vector<double> x;                   // SI
  std::vector<std::vector<double>> y;      // SI, per point: the replicate values
  double noise_rel = 0;                    // "# noise:" as a fraction (0: not given)
  double x_noise = 0;                      // "# x-noise:", SI
  bool holdout = false;
};

// Throws Error naming the file, line and value on anything malformed (no unit, a NaN, a
// non-number, a point with no value, x not increasing, fewer than 3 points).
Measured read_measured(const std::string& path);

// The noise model behind every weight: sigma(y) = a + b |y| per replicate, fitted to the
// replicates' spread (or the stated relative noise), the x uncertainty carried through the local
// slope (effective variance, sigma^2 + (dy/dx sigma_x)^2, the steeper side at a jump), sigma of
// the mean per point, and the lag-1 correlation rho of the replicate deviations along x (AR(1)).
struct Noise {
  std::vector<double> sigma_mean; // per point, SI
  double a = 0, b = 0, rho = 0;
  int replicates = 1;
  std::string source;             // "replicates", "stated", "assumed"
  double model_sd = 0;            // median SD of the model's packing mean, SI (0: one packing)
};
// Adds the model's own variance (of its mean over packings, per point) to sigma_mean.
void add_model_spread(Noise& n, const std::vector<double>& var);
Noise estimate_noise(const Measured& m);

// Whitened residuals: (model - mean) / sigma_mean, decorrelated with the AR(1) rho.
std::vector<double> whiten(const std::vector<double>& model, const Measured& m, const Noise& n);
std::vector<double> mean_values(const Measured& m);

// A curve as the workflow uses it: the data, its noise model, the means.
struct Curve {
  Measured m;
  Noise n;
  std::vector<double> mean;
};
Curve make_curve(Measured m, bool holdout);

} // namespace interlock::postproc::diagnose
