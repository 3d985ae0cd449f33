#include "interlock/postproc/resistance.hpp"

#include <cmath>

namespace interlock::postproc {

Resistance resistance(const Frame& f, const std::vector<char>& rib, double alpha_c, double clamp_fx,
                      double total_fx) {
  Resistance r;
  const double cmin = std::cos(alpha_c);
  auto grid = [&](int id) { return (f.flags[id] & 2) != 0; };
  for (size_t c = 0; c < f.cids.size(); ++c) {
    if (f.ckind[c] != 0)
      continue;
    const int a = f.cids[c][0], b = f.cids[c][1];
    // Which side is the transverse rib; the other must be aggregate.
    int rib_side = -1;
    if (rib[a] && !grid(b))
      rib_side = 0;
    else if (rib[b] && !grid(a))
      rib_side = 1;
    if (rib_side < 0)
      continue;
    // Stored: normal from the first id to the second, forces on the second.
    const auto& n = f.cnormal[c];
    const double F_on_second_x = f.cfn[c] * n[0] + f.cfs[c][0];
    const double nx_grid_to_particle = rib_side == 0 ? n[0] : -n[0];
    const double fx_on_grid = rib_side == 0 ? -F_on_second_x : F_on_second_x;
    if (nx_grid_to_particle >= cmin) {
      r.pr_g -= fx_on_grid;
      ++r.passive_contacts;
    }
  }
  r.clamp = clamp_fx;
  r.total = total_fx;
  r.fr_gs = clamp_fx - r.pr_g;
  r.fr_s = total_fx - clamp_fx;
  return r;
}

} // namespace interlock::postproc
