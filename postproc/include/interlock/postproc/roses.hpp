#pragma once
// Contact-normal and normal-force roses in a plane, with second-order Fourier fits (Rothenburg
// & Bathurst 1989; PHYSICS.md "Fabric and contact roses"), and the 3-D fabric tensor.
#include "interlock/postproc/run_file.hpp"

#include <array>
#include <string>
#include <vector>

namespace interlock::postproc {

struct RoseInput {
  std::vector<Vec3> normal; // unit contact normals
  std::vector<double> fn;   // normal forces (same length), N
};

struct RoseFit {
  std::vector<double> bin_centre;   // rad, over [0, 2 pi), each contact counted with n and -n
  std::vector<double> frequency;    // fraction of contacts per radian
  std::vector<double> mean_force;   // mean normal force per bin, N (0 where empty)
  double ac = 0, theta_c = 0;       // fabric anisotropy and principal direction (rad, [0, pi))
  double f0 = 0, an = 0, theta_n = 0; // force fit
  std::array<std::array<double, 3>, 3> fabric{}, anisotropy{}; // phi_ij and (15/2) phi'_ij
  size_t contacts = 0;
};

// `plane` "xz" (default), "xy" or "yz": theta = atan2(second, first) of the projected normal.
RoseFit fit_roses(const RoseInput& in, const std::string& plane, double bin_deg);

// Contacts of a frame after the filters: kind "all", "aggregate" (aggregate-aggregate: neither
// sphere in a grid), "grid" (grid-aggregate), "wall"; region z_lo..z_hi (m) on the contact point.
RoseInput select_contacts(const Frame& f, const std::string& kind, double z_lo, double z_hi);

void write_rose_table(const std::string& csv, const RoseFit& r);
void write_rose_figure(const std::string& png, const RoseFit& r, const std::string& title);

} // namespace interlock::postproc
