#pragma once
// A specimen built in two layers with an optional grid between them (seed 002's procedure, used
// by the pullout and the direct shear box): the lower layer filled, deposited and compacted
// under a lid to the grid level; two frictionless protective walls around the grid plane; the
// grid inserted; the upper layer filled, deposited and compacted by the top plate; the
// protective walls removed and the specimen settled with the aggregate's own friction.
#include "interlock/solver/protocols/prep.hpp"

#include <functional>
#include <memory>

namespace interlock::solver::prep {

struct Layered {
  // Plan regions of the two layers (x, y of lo and hi; z is set here).
  V4 lower_lo, lower_hi, upper_lo, upper_hi;
  double level = 0;   // the interface (grid mid-plane), m
  double gap = 0;     // the protective walls' half gap about the level (prep::protective_half_gap; 0: no grid), m
  double top = 0;     // nominal top of the upper layer, m
  double radius = 0;  // > 0: both layers are the vertical cylinder of this radius about their regions' axis
  size_t lid = 0, top_plate = 0;         // walls with normal -z; the lid holds the lower layer
  long grid = -1;                        // Setup::grids index, or -1: no grid
  V4 grid_offset;
  std::vector<size_t> on_insert_off;     // walls switched off when the grid goes in (a slot cover)
  std::vector<size_t> on_insert_on;      // walls switched on then (the protective walls)
  std::vector<size_t> removed;           // walls switched off after the upper compaction (or before it:
                                         // SpecimenKeys::walls_off_before_compaction)
  std::vector<size_t> removed_after;     // walls switched off after the upper compaction in either case
                                         // (the triaxial's mould, which holds the pour above the membrane)
};

// Appends the stages lower.deposit, lower.compact, upper.deposit, upper.compact, walls.removed;
// each layer's mass, clumps and initial porosity go into the report as lower.* and upper.*.
void add_layered_stages(Setup& st, const Layered& l, const SpecimenKeys& k,
                        std::shared_ptr<const ClumpLibrary> lib, const std::string& where);

double plan_area(const V4& lo, const V4& hi);


// The normal stress on a plate with normal -z over `area` (compression positive), Pa.
double plate_stress(const Setup& st, size_t plate, double area);

// The loading stage "normal.load": the plate servos to `stress` (or, with `weight`, becomes a
// dead weight of stress x area on the specimen, of mass `mass` kg, 0: that load's own mass,
// times the density scaling) and the stage ends when the plate stress is within `tolerance` of
// it in equilibrium. The plate keeps that control for the rest of the run. Its end reports the
// specimen (specimen.*: height from the floor z = 0, dry density over the volume `volume(top
// z)`, the lower + upper layers' mass), and pull.plate_z0 [m], the plate height settlements
// count from.
struct NormalLoad {
  size_t plate = 0;
  double area = 0, stress = 0, tolerance = 0.03, gain = 0, max_speed = 0;
  bool weight = false;
  double mass = 0;
  double max_time = 0; // the stage's longest duration (0: the preparation's)
  double rest_speed = 0, rest_window = 1; // plate = weight: end only once it settles slower than rest_speed
  std::function<double(double)> volume;
};
Stage normal_load(const NormalLoad& n, const SpecimenKeys& k);
void declare_normal_load(ParamSet& p, const char* stress_default, const char* stress_doc);
NormalLoad read_normal_load(const ParamSet& p);

// SpecimenKeys::grid_grow: the stage "grid.grow" (after walls.removed, before the loading stage):
// the grid goes into the finished specimen with its spheres at 2 % of their radii, grown to their
// own over grow_time under the specimen's loads (`load`: the loading stage's enter, a servo plate
// or a confinement), then the specimen settles.
Stage grid_grow(const Layered& l, const SpecimenKeys& k, std::function<void(Setup&)> load);
// Where the protective walls stand about the interface, half the grid's thickness and the
// clearance `hp` (Layered::gap) from it; with the grid grown in, at the interface itself (the
// layers then as the aggregate alone's).
inline double protective_half_gap(const SpecimenKeys& k, double hp) { return k.grid_grow ? 0 : hp; }

// Box parts: an infinite plane acting on its front side, and a rectangle (both sides) centred at
// `centre` with in-plane axes u and normal x u.
Wall plane_wall(const std::string& name, const V4& point, const V4& normal, int material);
Wall rect_wall(const std::string& name, const V4& centre, const V4& normal, const V4& u, double half_u,
               double half_v, int material);

} // namespace interlock::solver::prep
