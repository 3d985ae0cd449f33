#pragma once
// Resistance components in interface shear (seed 001 eqs 18-19). Convention: the shear runs
// along +x (the grid, clamped to the lower box, moves +x against the aggregate above); f_x is
// the force the aggregate exerts ON THE GRID; resistances come out positive:
//   PR_g  = -sum f_x over contacts of transverse-rib spheres (family CMD) with aggregate whose
//           normal (grid -> particle) lies within alpha_c of +x (the rib's leading face);
//   FR_gs = F_clamp - PR_g, with F_clamp the clamp's force on the grid along x;
//   FR_s  = F_total - F_clamp.
#include "interlock/postproc/run_file.hpp"

namespace interlock::postproc {

struct Resistance {
  double pr_g = 0, fr_gs = 0, fr_s = 0, total = 0, clamp = 0;
  size_t passive_contacts = 0;
};

// `grid_flags`: per sphere id, whether it is a transverse-rib grid sphere.
Resistance resistance(const Frame& f, const std::vector<char>& transverse_rib, double alpha_c,
                      double clamp_fx, double total_fx);

} // namespace interlock::postproc
