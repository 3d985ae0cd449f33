#include "interlock/gridgen/grid_spec.hpp"

#include "interlock/core/error.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace interlock::gridgen {
namespace {

struct ClassDefault {
  BondClass cls;
  const char* emod;
  const char* what;
};
// Seed 000 (pullout, 65 mm biaxial PP): MD 4e4 MPa, CMD 3.52e4 MPa, kappa 100. The seeds give
// no values for cross-rib, vertical and junction bonds: they take the CMD value (cross,
// vertical) and the MD value (junction); diagonal (triaxial) ribs take the MD value.
constexpr ClassDefault kClassDefaults[kBondClassCount] = {
    {BondClass::AlongMD, "4e4", "along MD (longitudinal) ribs"},
    {BondClass::AlongCMD, "3.52e4", "along CMD (transverse) ribs"},
    {BondClass::AlongDiag, "4e4", "along diagonal ribs (triaxial)"},
    {BondClass::CrossRib, "3.52e4", "across a rib, in plane"},
    {BondClass::Vertical, "3.52e4", "vertical (between layers)"},
    {BondClass::Junction, "4e4", "inside junctions"},
};

std::string bkey(BondClass c, const char* k) { return fmt::format("bond.{}.{}", bond_class_key(c), k); }

} // namespace

double GridSpec::rib_pitch() const {
  return type == GridType::Biaxial ? pitch_md : side * std::sqrt(3.0) / 2.0;
}

void declare_grid_params(ParamSet& p) {
  p.choice("type", "biaxial", {"biaxial", "triaxial"},
           "grid type: square/rectangular (biaxial) or triangular (triaxial) apertures");
  p.real("aperture", "65", Dim::Length, "mm", 0, kInf, true,
         "biaxial: centre-to-centre junction pitch in MD and CMD; triaxial: rib length between "
         "junction centres (side of the triangle)");
  p.real("pitch-md", "0", Dim::Length, "mm", 0, kInf, false,
         "biaxial MD junction pitch (0: --aperture)");
  p.real("pitch-cmd", "0", Dim::Length, "mm", 0, kInf, false,
         "biaxial CMD junction pitch (0: --aperture)");
  p.integer("apertures-md", 3, 0, 100000,
            "apertures along MD (x); triaxial: columns of triangles (0: from --length)");
  p.integer("apertures-cmd", 3, 0, 100000,
            "apertures along CMD (y); triaxial: rows (0: from --width)");
  p.real("length", "0", Dim::Length, "mm", 0, kInf, false,
         "specimen length along MD; sets --apertures-md to the whole apertures that fit");
  p.real("width", "0", Dim::Length, "mm", 0, kInf, false,
         "specimen width along CMD; sets --apertures-cmd to the whole apertures that fit");
  p.real("rib-width-junction", "8", Dim::Length, "mm", 0, kInf, true,
         "rib width where the rib meets a junction (seed 001: 8 mm)");
  p.real("rib-width-mid", "4", Dim::Length, "mm", 0, kInf, true,
         "rib width at mid-rib; linear taper from the junction (seed 001: 4 mm)");
  p.real("rib-thickness", "3.5", Dim::Length, "mm", 0, kInf, true, "rib thickness (seed 001: 3.5 mm)");
  p.real("junction-thickness", "5", Dim::Length, "mm", 0, kInf, true,
         "junction thickness (seed 001: 5 mm)");
  p.real("junction-size", "0", Dim::Length, "mm", 0, kInf, false,
         "junction side (biaxial, square) or node diameter (triaxial); 0: rib width at the "
         "junction (biaxial), 2.4 x that (triaxial, so that six ribs meet without overlap)");
  p.integer("across", 3, 1, 15, "spheres across the rib width (3: edge, middle, edge)");
  p.integer("layers", 1, 1, 2, "sphere layers through the rib: 1 (strings) or 2 (two-layer model)");
  p.integer("junction-extra", 0, 0, 1000,
            "extra spheres inside each junction, at interstitial sites, for torsional rigidity "
            "(seed 003: 25 per triangular junction)");
  p.real("bond-gap", "0.75", Dim::Length, "mm", 0, kInf, false,
         "bonds form between spheres whose surface gap is below this (seeds 000/001: 0.75 mm)");
  p.real("clamp-length", "0", Dim::Length, "mm", 0, kInf, false,
         "length of rib stubs in front of the first junction column (x < 0), tagged clamp");
  p.choice("trim-transverse", "none", {"none", "front", "back"},
           "remove the transverse (CMD) ribs of the first (front) or last (back) junction column");
  p.real("density", "972", Dim::Density, "kg/m3", 0, kInf, true, "grid material density (seeds: 972)");
  p.real("contact-emod", "3.52e4", Dim::Stress, "MPa", 0, kInf, true,
         "contact effective modulus E* of grid spheres (seed 000: 3.52e4 MPa)");
  p.real("contact-kappa", "1", Dim::None, "", 0, kInf, true, "contact stiffness ratio kn/ks");
  p.real("friction", "0.44", Dim::None, "", 0, 10, false, "grid friction coefficient (seed 000: 0.44)");
  p.real("local-damping", "0.7", Dim::None, "", 0, 1, false, "local damping coefficient");
  for (const auto& d : kClassDefaults) {
    const std::string what = d.what;
    p.real(bkey(d.cls, "emod"), d.emod, Dim::Stress, "MPa", 0, kInf, true,
           "bond effective modulus E*, " + what);
    p.real(bkey(d.cls, "kappa"), "100", Dim::None, "", 0, kInf, true,
           "bond stiffness ratio kn/ks, " + what);
    p.real(bkey(d.cls, "radius-multiplier"), "1", Dim::None, "", 0, 10, true,
           "bond radius multiplier, " + what);
    p.real(bkey(d.cls, "sigma-c"), "1e20", Dim::Stress, "MPa", 0, kInf, true,
           "bond tensile strength (default: unbreakable), " + what);
    p.real(bkey(d.cls, "tau-c"), "1e20", Dim::Stress, "MPa", 0, kInf, true,
           "bond shear strength (default: unbreakable), " + what);
    p.real(bkey(d.cls, "soft-eps1"), "0.02", Dim::None, "", 0, 10, true,
           "softening: local strain where the 2nd modulus range starts, " + what);
    p.real(bkey(d.cls, "soft-eps2"), "0.05", Dim::None, "", 0, 10, true,
           "softening: local strain where the 3rd modulus range starts, " + what);
    p.real(bkey(d.cls, "soft-l1"), "1.0", Dim::None, "", 0, 10, true,
           "softening: modulus factor lambda1 up to soft-eps1, " + what);
    p.real(bkey(d.cls, "soft-l2"), "0.7", Dim::None, "", 0, 10, true,
           "softening: modulus factor lambda2 from soft-eps1 to soft-eps2, " + what);
    p.real(bkey(d.cls, "soft-l3"), "0.7", Dim::None, "", 0, 10, true,
           "softening: modulus factor lambda3 beyond soft-eps2, " + what);
  }
}

GridSpec grid_spec(const ParamSet& p) {
  GridSpec g;
  const std::string src = "parameters";
  g.type = p.get_text("type") == "triaxial" ? GridType::Triaxial : GridType::Biaxial;
  const double ap = p.get_real("aperture");
  g.pitch_md = p.get_real("pitch-md") > 0 ? p.get_real("pitch-md") : ap;
  g.pitch_cmd = p.get_real("pitch-cmd") > 0 ? p.get_real("pitch-cmd") : ap;
  g.side = ap;
  if (g.type == GridType::Triaxial && (p.get_real("pitch-md") > 0 || p.get_real("pitch-cmd") > 0))
    fail(src, "pitch-md", p.value_text("pitch-md"),
         "separate pitches apply to biaxial grids; a triaxial grid takes --aperture (rib length)");
  g.rib_w_junction = p.get_real("rib-width-junction");
  g.rib_w_mid = p.get_real("rib-width-mid");
  g.rib_t = p.get_real("rib-thickness");
  g.junction_t = p.get_real("junction-thickness");
  g.across = static_cast<int>(p.get_int("across"));
  g.layers = static_cast<int>(p.get_int("layers"));
  g.junction_extra = static_cast<int>(p.get_int("junction-extra"));
  g.bond_gap = p.get_real("bond-gap");
  g.clamp_length = p.get_real("clamp-length");
  const std::string trim = p.get_text("trim-transverse");
  g.trim = trim == "front" ? Trim::Front : trim == "back" ? Trim::Back : Trim::None;
  const double js = p.get_real("junction-size");
  g.junction_size = js > 0 ? js : (g.type == GridType::Biaxial ? 1.0 : 2.4) * g.rib_w_junction;

  // Along MD a biaxial pitch is pitch_md; a triaxial column is the rib pitch side*sqrt(3)/2.
  const double step_md = g.type == GridType::Biaxial ? g.pitch_md : g.rib_pitch();
  const double step_cmd = g.type == GridType::Biaxial ? g.pitch_cmd : g.side;
  g.n_md = static_cast<int>(p.get_int("apertures-md"));
  g.n_cmd = static_cast<int>(p.get_int("apertures-cmd"));
  if (p.get_real("length") > 0)
    g.n_md = static_cast<int>(std::floor(p.get_real("length") / step_md + 1e-9));
  if (p.get_real("width") > 0)
    g.n_cmd = static_cast<int>(std::floor(p.get_real("width") / step_cmd + 1e-9));
  if (g.n_md < 1)
    fail(src, p.get_real("length") > 0 ? "length" : "apertures-md",
         p.get_real("length") > 0 ? p.value_text("length") : p.value_text("apertures-md"),
         "the specimen must hold at least one aperture along MD");
  if (g.n_cmd < 1)
    fail(src, p.get_real("width") > 0 ? "width" : "apertures-cmd",
         p.get_real("width") > 0 ? p.value_text("width") : p.value_text("apertures-cmd"),
         "the specimen must hold at least one aperture along CMD");

  const double wmax = std::max(g.rib_w_junction, g.rib_w_mid);
  if (g.type == GridType::Biaxial) {
    const double pmin = std::min(g.pitch_md, g.pitch_cmd);
    if (wmax >= pmin || g.junction_size >= pmin)
      fail(src, "rib-width-junction", p.value_text("rib-width-junction"),
           fmt::format("ribs ({} mm) or junctions ({} mm) as wide as the aperture pitch ({} mm) "
                       "leave no aperture",
                       wmax * 1e3, g.junction_size * 1e3, pmin * 1e3));
  } else {
    const double inradius = g.side / (2 * std::sqrt(3.0));
    if (wmax / 2 >= inradius || g.junction_size >= g.side)
      fail(src, "rib-width-junction", p.value_text("rib-width-junction"),
           fmt::format("ribs ({} mm) or nodes ({} mm) too wide for triangles of side {} mm: "
                       "no aperture is left",
                       wmax * 1e3, g.junction_size * 1e3, g.side * 1e3));
  }
  if (g.layers == 2 && g.rib_t <= 0)
    fail(src, "rib-thickness", p.value_text("rib-thickness"), "must be positive");

  for (int c = 0; c < kBondClassCount; ++c) {
    const auto bc = static_cast<BondClass>(c);
    BondParams b;
    b.emod = p.get_real(bkey(bc, "emod"));
    b.kappa = p.get_real(bkey(bc, "kappa"));
    b.lambda_r = p.get_real(bkey(bc, "radius-multiplier"));
    b.sigma_c = p.get_real(bkey(bc, "sigma-c"));
    b.tau_c = p.get_real(bkey(bc, "tau-c"));
    b.soft_eps1 = p.get_real(bkey(bc, "soft-eps1"));
    b.soft_eps2 = p.get_real(bkey(bc, "soft-eps2"));
    b.soft_l1 = p.get_real(bkey(bc, "soft-l1"));
    b.soft_l2 = p.get_real(bkey(bc, "soft-l2"));
    b.soft_l3 = p.get_real(bkey(bc, "soft-l3"));
    if (b.soft_eps2 <= b.soft_eps1)
      fail(src, bkey(bc, "soft-eps2"), p.value_text(bkey(bc, "soft-eps2")),
           "must be greater than soft-eps1 (" + p.value_text(bkey(bc, "soft-eps1")) + ")");
    g.bonds[c] = b;
  }
  g.material.density = p.get_real("density");
  g.material.contact_emod = p.get_real("contact-emod");
  g.material.contact_kappa = p.get_real("contact-kappa");
  g.material.friction = p.get_real("friction");
  g.material.local_damping = p.get_real("local-damping");
  return g;
}

} // namespace interlock::gridgen
