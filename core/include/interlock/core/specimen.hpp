#pragma once
// The data model of a bonded-sphere specimen (a geogrid): spheres with tags, parallel bonds with
// their class, per-class bond parameters, the grid material, the elements (junctions and ribs)
// the tags refer to, the generator's checks and the provenance. One definition, used by gridgen,
// the solver and postproc; its HDF5 layout is in specimen_io and docs/formats.md.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace interlock {

using Vec3 = std::array<double, 3>;

enum class ElementKind : std::int8_t { Junction = 0, Rib = 1 };
// Rib family. Biaxial: MD (x, longitudinal) and CMD (y, transverse). Triaxial: CMD ribs along y,
// and two diagonal families at +60 and -60 degrees from the CMD axis (DiagA, DiagB).
enum class Family : std::int8_t { None = 0, MD = 1, CMD = 2, DiagA = 3, DiagB = 4 };
enum class Layer : std::int8_t { Single = 0, Bottom = 1, Top = 2, Extra = 3 };
enum class BondClass : std::int8_t {
  AlongMD = 0,
  AlongCMD = 1,
  AlongDiag = 2,
  CrossRib = 3,
  Vertical = 4,
  Junction = 5
};
constexpr int kBondClassCount = 6;
const char* bond_class_key(BondClass c); // "md", "cmd", "diag", "cross", "vertical", "junction"
const char* family_name(Family f);

struct SphereTags {
  std::int32_t element = -1; // junction id (kind Junction) or rib id (kind Rib)
  ElementKind kind = ElementKind::Rib;
  Family family = Family::None;
  double u = -1.0;           // position along the rib: 0 at junction_a, 1 at junction_b; -1 junction
  std::int8_t lateral = 0;   // index across the rib width (0 .. across-1), junction: -1
  bool edge = false;         // outermost across the width (rib edge) vs middle
  Layer layer = Layer::Single;
  bool clamp = false;
};

struct Spheres {
  std::vector<Vec3> pos; // m
  std::vector<double> radius; // m
  std::vector<SphereTags> tag;
  size_t size() const { return pos.size(); }
  void add(const Vec3& p, double r, const SphereTags& t) {
    pos.push_back(p);
    radius.push_back(r);
    tag.push_back(t);
  }
};

struct Bonds {
  std::vector<std::array<std::int32_t, 2>> pair;
  std::vector<BondClass> cls;
  std::vector<double> d0; // centre distance at formation, m (reference for strain)
  size_t size() const { return pair.size(); }
};

// Linear parallel bond parameters of one class (PHYSICS.md; seed 001 eqs 1-8, seed 000 eqs 1-2).
struct BondParams {
  double emod = 0;       // effective modulus E*_bar, Pa
  double kappa = 100;    // stiffness ratio k_n/k_s
  double lambda_r = 1;   // radius multiplier
  double sigma_c = 1e100; // tensile strength, Pa
  double tau_c = 1e100;  // shear strength, Pa
  double soft_eps1 = 0.02, soft_eps2 = 0.05; // local strain thresholds of the softening table
  double soft_l1 = 1.0, soft_l2 = 0.7, soft_l3 = 0.7; // modulus factors in the three ranges
};

struct GridMaterial {
  double density = 972;     // kg/m3
  double contact_emod = 0;  // contact effective modulus E*, Pa
  double contact_kappa = 1; // k_n/k_s
  double friction = 0.44;
  double local_damping = 0.7;
};

struct Junction {
  Vec3 centre{};
};
struct Rib {
  Family family = Family::None;
  std::int32_t junction_a = -1, junction_b = -1; // -1: free end (a clamp stub)
  Vec3 start{}, end{}; // axis end points (junction centres, or the stub's free end)
};

struct Provenance {
  std::string tool, version, command_line, parameters_toml;
};

struct Specimen {
  Spheres spheres;
  Bonds bonds;
  std::array<BondParams, kBondClassCount> bond_params{};
  GridMaterial material;
  std::vector<Junction> junctions;
  std::vector<Rib> ribs;
  std::string grid_type; // "biaxial" | "triaxial"
  std::vector<std::pair<std::string, double>> checks; // named figures, SI units in the name
  Provenance provenance;
};

} // namespace interlock
