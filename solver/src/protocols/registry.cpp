#include "interlock/solver/protocols/protocol.hpp"

#include "interlock/core/error.hpp"

namespace interlock::solver {

namespace {
// The normal load (prep::declare_normal_load) and the pull or shear that follows it.
#define INTERLOCK_NORMAL_LOAD_KEYS                                                                           \
  "normal_stress plate plate_mass servo_gain servo_max_speed stress_tolerance normal_load_time plate_rest_speed " \
  "plate_rest_window"
constexpr const char* kPulloutTestKeys = INTERLOCK_NORMAL_LOAD_KEYS " pull_mass_scaling grid_release";
constexpr const char* kShearTestKeys = INTERLOCK_NORMAL_LOAD_KEYS;
#undef INTERLOCK_NORMAL_LOAD_KEYS
constexpr const char* kPullKeys = "pull_rate ramp pull_distance";
constexpr const char* kShearKeys = "shear_rate ramp shear_distance peak_window shear_frames";
// The triaxial's cyclic loading acts from the first cycle on, its monotonic loading from the
// compression on (each is absent from the other's stages, where it never acts); the number of
// cycles only adds or takes stages after the saved one.
constexpr const char* kCyclicKeys = "deviator load_time rest_time platen platen_mass load_mass_scaling cycles";
constexpr const char* kMonotonicKeys = "axial_rate axial_ramp axial_strain peak_window load_mass_scaling";
// A grid released at the pull takes its pull mass only there.
const char* pullout_motion_keys(const ParamSet& p) {
  return p.get_text("grid_release") == "pull" ? "pull_mass_scaling" : "";
}
} // namespace

const std::vector<Protocol>& protocols() {
  static const std::vector<Protocol> p = {
      {"rib-tension", declare_rib_tension,
       "single-rib (or multi-rib) tension, MD or CMD: force per rib and per metre against strain, J2% "
       "secant (ASTM D6637; seeds 002, 003)",
       build_rib_tension},
      {"aperture-extension", declare_aperture_extension,
       "two-aperture extension: held and pulled in MD at the middles of the end transverse ribs; "
       "force, the middle transverse rib's upward curl hf, hf/d (seeds 000, 001)",
       build_aperture_extension},
      {"pullout", declare_pullout,
       "pullout box with a front slot, servo normal stress on top, clamp pulled outside the box at a "
       "ramped then constant rate (seeds 000, 002, 003)",
       build_pullout, kPulloutTestKeys, "normal.load", kPullKeys, "pull", pullout_motion_keys},
      {"direct-shear", declare_direct_shear,
       "direct shear box, aggregate alone or a grid-aggregate interface: upper box fixed over a longer "
       "lower box moved at a ramped then constant rate, servo normal stress on top (seed 001)",
       build_direct_shear, kShearTestKeys, "normal.load", kShearKeys, "shear"},
      {"triaxial", declare_triaxial,
       "repeated-load triaxial: a cylinder in a radial-only segmented membrane at the confining stress, a "
       "haversine deviator on the top platen, permanent settlement per cycle, grid or none (seed 004); or "
       "monotonic: the platen at a constant rate, peak deviator and friction angle",
       build_triaxial, kCyclicKeys, "cycle.1", kMonotonicKeys, "compress"},
  };
  return p;
}

const Protocol& find_protocol(const std::string& name, const std::string& where) {
  std::string known;
  for (const auto& p : protocols()) {
    if (name == p.name)
      return p;
    known += (known.empty() ? "" : ", ") + std::string(p.name);
  }
  fail(where + " [protocol]", "test", name, "unknown test (known: " + known + ")");
}

} // namespace interlock::solver
