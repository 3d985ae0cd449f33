#pragma once
// What a geogrid is made of: geometry, sphere model, bond classes and material. Declared once
// as parameters (declare_grid_params), read back validated (grid_spec).
#include "interlock/core/params.hpp"
#include "interlock/core/specimen.hpp"

#include <string>
#include <vector>

namespace interlock::gridgen {

enum class GridType { Biaxial, Triaxial };
enum class Trim { None, Front, Back };

struct GridSpec {
  GridType type = GridType::Biaxial;
  double pitch_md = 0.065, pitch_cmd = 0.065; // biaxial junction pitch, m
  double side = 0.075;                        // triaxial rib length between junction centres, m
  int n_md = 3, n_cmd = 3;                    // apertures (biaxial) / columns x rows (triaxial)
  double rib_w_junction = 8e-3, rib_w_mid = 4e-3, rib_t = 3.5e-3;
  double junction_t = 5e-3, junction_size = 8e-3; // square side (biaxial) / node diameter (tri)
  int across = 3, layers = 1, junction_extra = 0;
  double bond_gap = 0.75e-3;
  double clamp_length = 0;
  Trim trim = Trim::None;
  std::array<BondParams, kBondClassCount> bonds{};
  GridMaterial material;

  double rib_pitch() const; // spacing of parallel ribs: biaxial CMD-rib spacing = pitch_md
};

// Declares every gridgen parameter (name, default, unit, range, doc) on `p`.
void declare_grid_params(ParamSet& p);
// Reads and cross-checks the parameters (a rib wider than the aperture, ...). Throws Error.
GridSpec grid_spec(const ParamSet& p);

struct Preset {
  std::string name, description;
  std::vector<std::pair<std::string, std::string>> values; // parameter key -> value text
};
const std::vector<Preset>& presets();
// Applies a preset's values to `p` (before the user's own values). Throws on an unknown name.
void apply_preset(ParamSet& p, const std::string& name);

} // namespace interlock::gridgen
