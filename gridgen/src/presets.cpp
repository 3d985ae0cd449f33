// The grids of the seed papers (../shared/REFERENCE.md). Where a seed is silent the preset says
// what it borrows; docs/gridgen.md repeats these notes.
#include "interlock/core/error.hpp"
#include "interlock/gridgen/grid_spec.hpp"

namespace interlock::gridgen {
namespace {

using KV = std::vector<std::pair<std::string, std::string>>;

// Seed 003 (PFC stiffness form, bond radius 1.0 mm): in-plane ("LD") kn 4.03e11 N/m3,
// ks 5e5 N/m3, sigma 1.7e8 Pa, tau 1.4e7 Pa; vertical ("TD") kn 3.8e9, ks 5e5, sigma 1.57e7,
// tau 1e7. Converted to the deformability form with L = 2 r = 1.333 mm (r = 4 mm / 6, the rib
// spheres of the two-layer model): E* = kn L; kappa = kn/ks; radius multiplier 1.0 mm / r = 1.5.
KV seed003_bonds() {
  KV v;
  for (const char* c : {"md", "cmd", "diag", "cross", "junction"}) {
    const std::string k = std::string("bond.") + c + ".";
    v.insert(v.end(), {{k + "emod", "537.3"}, {k + "kappa", "806000"},
                       {k + "radius-multiplier", "1.5"}, {k + "sigma-c", "170"},
                       {k + "tau-c", "14"}, {k + "soft-l2", "1"}, {k + "soft-l3", "1"}});
  }
  v.insert(v.end(), {{"bond.vertical.emod", "5.067"}, {"bond.vertical.kappa", "7600"},
                     {"bond.vertical.radius-multiplier", "1.5"}, {"bond.vertical.sigma-c", "15.7"},
                     {"bond.vertical.tau-c", "10"}, {"bond.vertical.soft-l2", "1"},
                     {"bond.vertical.soft-l3", "1"}});
  return v;
}

KV seed003_profile() {
  return {{"rib-width-junction", "4"}, {"rib-width-mid", "4"}, {"rib-thickness", "1.7"},
          {"junction-thickness", "7"}, {"layers", "2"}, {"across", "3"}};
}

KV join(KV a, const KV& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

KV linear_softening() {
  KV v;
  for (const char* c : {"md", "cmd", "diag", "cross", "vertical", "junction"})
    v.insert(v.end(), {{std::string("bond.") + c + ".soft-l2", "1"},
                       {std::string("bond.") + c + ".soft-l3", "1"}});
  return v;
}

std::vector<Preset> make_presets() {
  std::vector<Preset> p;
  p.push_back({"seed000-biaxial65",
               "65 mm biaxial PP grid of the pullout study (seed 000): bonds MD 4e4 / CMD 3.52e4 "
               "MPa, kappa 100, softening 1.0/0.7/0.7 at 2 %/5 %; rib profile borrowed from seed "
               "001 (8 -> 4 mm, 3.5 mm ribs, 5 mm junctions), one layer",
               {{"type", "biaxial"}, {"aperture", "65"}, {"apertures-md", "4"},
                {"apertures-cmd", "4"}, {"contact-emod", "3.52e4"}, {"friction", "0.44"}}});
  p.push_back({"seed001-biaxial40",
               "40 mm biaxial grid of the direct-shear study (seed 001): ribs 8 -> 4 mm wide, "
               "3.5 mm thick, 5 mm junctions; bonds MD 8e2 / CMD 6e2 MPa, kappa 100, linear "
               "(no softening: strains stay below 5 %); contact E* 6e2 MPa, mu 0.43",
               join({{"type", "biaxial"}, {"aperture", "40"}, {"apertures-md", "7"},
                     {"apertures-cmd", "7"}, {"rib-width-junction", "8"}, {"rib-width-mid", "4"},
                     {"rib-thickness", "3.5"}, {"junction-thickness", "5"},
                     {"contact-emod", "6e2"}, {"friction", "0.43"}, {"bond.md.emod", "8e2"},
                     {"bond.cmd.emod", "6e2"}, {"bond.diag.emod", "8e2"},
                     {"bond.cross.emod", "6e2"}, {"bond.vertical.emod", "6e2"},
                     {"bond.junction.emod", "8e2"}},
                    linear_softening())});
  p.push_back({"seed003-square65",
               "square SSLA30-type grid of seed 003: 65 x 65 mm, ribs 4.0 x 1.7 mm, 7 mm nodes, "
               "two-layer 2 x 3 cross-section, 3 x 3 apertures (16 nodes); bonds: seed 003's "
               "values (given for its triangular grid) in-plane / vertical",
               join(join({{"type", "biaxial"}, {"aperture", "65"}, {"apertures-md", "3"},
                          {"apertures-cmd", "3"}, {"contact-emod", "3.52e4"}},
                         seed003_profile()),
                    seed003_bonds())});
  p.push_back({"seed003-triangular75",
               "triangular TX130-type grid of seeds 002/003: side 75 mm (rib pitch 65 mm), ribs "
               "4.0 x 1.7 mm, 7 mm thick nodes, two-layer, 25 extra spheres per junction, 20 "
               "apertures; bonds from seed 003 in-plane / vertical",
               join(join({{"type", "triaxial"}, {"aperture", "75"}, {"apertures-md", "4"},
                          {"apertures-cmd", "3"}, {"junction-extra", "25"}},
                         seed003_profile()),
                    seed003_bonds())});
  p.push_back({"seed004-rect46x64",
               "rectangular grid of the triaxial study (seed 004): 46 mm (MD) x 64 mm (CMD); "
               "seed 004 gives geometry only: bonds and profile from seeds 000/001",
               {{"type", "biaxial"}, {"pitch-md", "46"}, {"pitch-cmd", "64"},
                {"apertures-md", "6"}, {"apertures-cmd", "4"}}});
  p.push_back({"seed004-triangular60",
               "triangular grid of the triaxial study (seed 004): 60 mm ribs; geometry only in "
               "the seed: bonds from seed 000, rib profile and two-layer model from seed 003",
               join({{"type", "triaxial"}, {"aperture", "60"}, {"apertures-md", "5"},
                     {"apertures-cmd", "4"}, {"junction-extra", "25"}},
                    seed003_profile())});
  return p;
}

} // namespace

const std::vector<Preset>& presets() {
  static const std::vector<Preset> p = make_presets();
  return p;
}

void apply_preset(ParamSet& params, const std::string& name) {
  for (const auto& pr : presets()) {
    if (pr.name != name)
      continue;
    for (const auto& [k, v] : pr.values)
      params.set(k, v, "preset " + name);
    return;
  }
  std::string list;
  for (const auto& pr : presets())
    list += (list.empty() ? "" : ", ") + pr.name;
  fail("command line", "--preset", name, "unknown preset (known: " + list + ")");
}

} // namespace interlock::gridgen
