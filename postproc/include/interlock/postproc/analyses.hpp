#pragma once
// The analyses as a registry: one row per sub-command of `postproc`, each a function from a run
// file and options to tables (CSV) and figures (PNG) in the output folder.
#include "interlock/postproc/run_file.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace interlock::postproc {

struct Options {
  std::string out_dir = ".";
  long frame = -1;          // -1: the last frame
  double time = -1;         // >= 0: the frame nearest this time
  std::string grid;         // grid name ("" = the only one)
  std::string family = "MD";
  std::string plane = "xz";
  double bin_deg = 10;
  std::string contacts = "all";
  double z_lo = -1e300, z_hi = 1e300;
  double x_lo = -1e300, x_hi = 1e300, y_lo = -1e300, y_hi = 1e300; // porosity: the region (default: the aggregate's extent)
  double cyl_radius = 0;    // porosity: > 0, a cylinder about the region's centre line, m
  double voxel = 0;         // porosity: lattice spacing, m; 0: the smallest aggregate radius / 8, coarser only to keep to 2e8 points
  double slice = 0.005;     // shear band slice thickness, m
  double threshold = 0.02;  // curvature threshold, 1/unit
  std::string unit = "mm";
  double grid_z = NAN;      // m; NaN: mean height of the grid spheres
  double d50 = 0;           // m; 0: mean diameter of the free spheres
  double alpha_c_deg = 55;  // seed 001: pi/2 - theta_c with theta_c ~ 35 deg
  std::string clamp_series, total_series;
  std::string field = "section";
  double section_y = 0, section_half = 0.01;
  int wall = 0, plate_body = -1;
  double height_bin = 0.01;
  std::string x_series, y_series;
  std::string stage;        // curves: only the rows of this stage ("" = all)
  bool quiet = false;
};

struct Analysis {
  const char* name;
  const char* doc;
  void (*run)(const RunFile&, const Options&, std::vector<std::string>& written);
};
const std::vector<Analysis>& analyses();

} // namespace interlock::postproc
