#pragma once
// Specimen preparation shared by the granular tests: clumps from a clumps.h5 library filled into
// a region to a grading at an initial porosity without overlaps, deposited under gravity,
// compacted by a moving plate to the target dry density, cycled to equilibrium (unbalanced
// force ratio below a stated value), and the achieved state reported.
#include "interlock/core/clumps.hpp"
#include "interlock/solver/setup.hpp"

#include <cmath>
#include <random>

namespace interlock::solver::prep {

// Sizes are equivalent-volume sphere diameters. The grading is log-linear by mass between
// D50/Cu and D50·Cu, so that D50 is the median and D60/D10 = Cu (Cu = 1: one size).
struct Grading {
  double d50 = 0.0168, cu = 1;
  double dmin() const { return d50 / cu; }
  double dmax() const { return d50 * cu; }
};
// Diameters drawn by number (density proportional to mass density / d^3) until their volume
// reaches `solid_volume`.
std::vector<double> draw_diameters(const Grading& g, double solid_volume, std::mt19937_64& rng);

// The keys every granular protocol declares (docs/scene.md), and their values.
void declare_specimen(ParamSet& p);
struct SpecimenKeys {
  std::string library, agg_material, wall_material;
  Grading grading;
  double porosity0 = 0.55, dry_density = 1600.5, solid_density = 2650;
  double deposit_time = 1, settle_time = 0.5, compact_speed = 0.2, compact_cap = 1e5, ubf = 0.02;
  double prep_mu_factor = 1;
  bool walls_off_before_compaction = false; // two layers: the interface walls go before the upper compaction
  bool grid_grow = false; // two layers: the grid grown into the finished specimen (no gap, no walls about it)
  double grow_time = 0;   // its duration (0: settle_time)
  long seed = 1;
};
SpecimenKeys read_specimen_keys(const Setup& st, const Scene& sc);

struct FillResult {
  long clumps = 0;
  double solid_volume = 0, mass = 0, porosity = 0, top = 0; // m3, kg (undensity-scaled), -, m
  // V_C: the clumps' own volume (each template's union of spheres, from its fidelity record); a
  // clump of inscribed spheres is smaller than the polyhedron whose mass it carries. NaN when a
  // template has no record.
  double clump_volume = 0;
};
// Fills the box [lo, hi] (clear of anything outside it) at `porosity`; when the bounding spheres
// do not fit, the box grows upwards and the looser initial state is reported. With `radius` > 0
// the region is the vertical cylinder of that radius about the box's axis.
FillResult fill(Setup& st, const ClumpLibrary& lib, const SpecimenKeys& k, const V4& lo, const V4& hi,
                std::uint64_t seed, double radius = 0);

double coordination_number(const Engine& e); // contacts per body (clump or free sphere), walls not counted
double specimen_top(const Engine& e);        // top of the highest aggregate sphere, m

// Stages. Every stage records its figures in the report under its name.
// Settling under gravity until the unbalanced force ratio is below `ubf` (after `min_t`).
Stage settle(const std::string& name, double max_t, double min_t, double ubf);
// The wall `wall` (normal -z) moves down at `speed` until the aggregate between `floor_z` and it
// (the fill `layer`: its mass in the report under "LAYER.mass [kg]") reaches `dry_density` over
// `area`, or its stress reaches `cap`; then holds until equilibrium. Reports density, porosity,
// coordination and height (and the clumps' solid fraction from "LAYER.clump_volume [m3]").
// Its time (deposit_time + settle_time) is extended while the plate is still moving down above
// its level, by up to the time it takes to travel `travel` (a tall layer, poured loose, has far
// to go).
Stage compact(const std::string& name, size_t wall, double floor_z, double area, const std::string& layer,
              const SpecimenKeys& k, double travel);
// Density, porosity, coordination number and height of the specimen under `top_z`; with the
// clumps' own volume (finite), also their solid fraction: how dense the packing is in the
// model's geometry, as opposed to the polyhedra's dry density.
void report_state(Setup& st, const std::string& prefix, double floor_z, double top_z, double area,
                  double mass, double solid_density, double clump_volume = NAN);
// The same for a specimen of `height` filling `volume` (boxes of unequal plan).
void report_state_volume(Setup& st, const std::string& prefix, double height, double volume, double mass,
                         double solid_density, double clump_volume = NAN);
// The clumps' volume of the layers "lower" and "upper" in the report (NaN if either is unknown).
double layers_clump_volume(const Report& r);
// Sets the sliding and rolling friction of a material with itself (preparation with reduced
// friction, PFC practice).
void set_friction(Setup& st, int material, double mu, double mu_r);

} // namespace interlock::solver::prep
