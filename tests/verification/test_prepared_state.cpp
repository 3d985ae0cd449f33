// Prepared states ([run] save_state / start_from): a specimen prepared once and sheared from its
// saved state ends exactly where the uninterrupted run does; what may differ (contact laws,
// contact effects, the loading keys before they act) is accepted and takes effect; anything else
// is refused naming the key; bad keys and files end in one line and write nothing.
#include "protocol_helpers.hpp"
#include "run_helpers.hpp"

#include "interlock/core/hash.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {
std::string scene() {
  static const std::string s = shear_scene("state_shear.toml", preset_grid("seed001-biaxial40", "state_grid.h5", "2", "2"),
                                           ball_library(), "grid = \"none\"\n");
  return s;
}
std::string path(const std::string& name) { return (cli_dir() / name).string(); }
Run run(const std::string& out, const std::string& sets) { return solver(scene() + " -q -o " + path(out) + " " + sets); }
std::string save(const std::string& file, const std::string& stage) {
  return "--set run.save_state=" + path(file) + " --set run.save_state_after=" + stage;
}
std::string from(const std::string& file) { return "--set run.start_from=" + path(file); }

// The state `in` as a build that did not know one key would have written it: into `out`, its
// identity without the line starting `line` (checkpoint.cpp's header: magic, version, the
// identity's hash and text, each text a 64-bit length and its bytes). Returns the lines dropped.
int drop_identity_line(const std::string& in, const std::string& out, const std::string& line) {
  std::ifstream f(in, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  constexpr size_t at_hash = 8 + 4, at_text = at_hash + 8 + 8;
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data() + at_hash + 8, 8);
  std::istringstream text(bytes.substr(at_text, n));
  std::string kept;
  int dropped = 0;
  for (std::string l; std::getline(text, l);)
    l.rfind(line, 0) == 0 ? void(++dropped) : void(kept += l + "\n");
  const std::uint64_t h = interlock::fnv1a(kept), m = kept.size();
  std::string head = bytes.substr(0, at_hash);
  head.append(reinterpret_cast<const char*>(&h), 8).append(reinterpret_cast<const char*>(&m), 8);
  std::ofstream(out, std::ios::binary) << head << kept << bytes.substr(at_text + n);
  return dropped;
}
} // namespace

TEST_CASE("prepared state: sheared from the saved specimen, the run ends bit for bit where the uninterrupted one does", "[verification][protocol][state]") {
  Run r = run("state_whole.h5", "");
  REQUIRE(r.code == 0);
  r = run("state_prep.h5", save("walls.state", "walls.removed"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE(fs::exists(path("walls.state")));
  // The preparing run ends after the stage it saved.
  CHECK(column(path("state_prep.h5"), "stage [-]").back() == 4);
  r = run("state_cont.h5", from("walls.state"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto a = last_positions(path("state_whole.h5")), b = last_positions(path("state_cont.h5"));
  REQUIRE(a.size() == b.size());
  CHECK(a == b);
  CHECK(report_value(path("state_cont.h5"), "shear.peak_force [N]") ==
        report_value(path("state_whole.h5"), "shear.peak_force [N]"));
  // The continued run's series start at its first stage, and it keeps the preparation's figures.
  CHECK(column(path("state_cont.h5"), "stage [-]").front() == 5);
  // Its rows are the uninterrupted run's from there on, sampled at the same times (the saved
  // run's schedule, not one restarted at the state's time).
  for (const char* name : {"time [s]", "shear.stress [Pa]", "wall.top.normal_stress [Pa]"}) {
    const auto whole = column(path("state_whole.h5"), name), cont = column(path("state_cont.h5"), name);
    INFO(name);
    REQUIRE(cont.size() < whole.size());
    CHECK(std::vector<double>(whole.end() - static_cast<long>(cont.size()), whole.end()) == cont);
  }
  CHECK(report_value(path("state_cont.h5"), "upper.compact.target_reached [-]") == 1);

  { // contact laws, contact effects and the loading keys may differ, and act
    r = run("state_mu.h5", from("walls.state") + " --set contact.agg.mu=0.3 --set effects.rolling_mu=0.1"
                                                  " --set protocol.normal_stress=40kPa");
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(report_value(path("state_mu.h5"), "specimen.plate_stress [Pa]") == Approx(40e3).epsilon(0.1));
    CHECK(report_value(path("state_mu.h5"), "shear.peak_force [N]") !=
          report_value(path("state_whole.h5"), "shear.peak_force [N]"));
  }
  { // a preparation key, or a loading key that already acted, is refused, naming it; nothing written
    r = run("state_bad.h5", from("walls.state") + " --set protocol.dry_density=1200");
    CHECK(r.code != 0);
    CHECK_THAT(r.err, Contains("dry_density") && Contains("prepared by a different scene"));
    r = run("state_load.h5", save("load.state", "normal.load"));
    REQUIRE(r.code == 0);
    r = run("state_bad.h5", from("load.state") + " --set protocol.normal_stress=40kPa");
    CHECK(r.code != 0);
    CHECK_THAT(r.err, Contains("normal_stress"));
    r = run("state_bad.h5", from("load.state") + " --set protocol.dry_density=1200");
    CHECK(r.code != 0);
    CHECK_THAT(r.err, Contains("dry_density"));
    CHECK_FALSE(fs::exists(path("state_bad.h5")));
    // The shear's own keys have not acted after the normal load: they may differ, and act.
    r = run("state_short.h5", from("load.state") + " --set protocol.shear_distance=1mm");
    INFO(r.err);
    REQUIRE(r.code == 0);
    const auto d = column(path("state_short.h5"), "shear.displacement [m]");
    CHECK(d.back() == Approx(1e-3).epsilon(0.05));
    CHECK(d.back() < 0.75 * column(path("state_whole.h5"), "shear.displacement [m]").back());
  }
}

TEST_CASE("prepared state: bad keys and files end in one line naming them, with nothing written", "[protocol][state][errors]") {
  Run r = run("state_err.h5", save("x.state", "no.such.stage"));
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("save_state_after") && Contains("no.such.stage") && Contains("walls.removed"));
  r = run("state_err.h5", "--set run.save_state=" + path("x.state"));
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("save_state_after"));
  r = run("state_err.h5", from("missing.state"));
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("missing.state") && Contains("does not exist"));
  std::ofstream(path("junk.state")) << "not a state";
  r = run("state_err.h5", from("junk.state"));
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("junk.state"));
  CHECK_FALSE(fs::exists(path("state_err.h5")));
  CHECK_FALSE(fs::exists(path("x.state")));
}

TEST_CASE("prepared state: one saved by a build that did not know a key is accepted while the key keeps its default", "[verification][protocol][state]") {
  Run r = run("state_known.h5", save("known.state", "walls.removed"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE(drop_identity_line(path("known.state"), path("older.state"), "protocol.\"grow_time\" = ") == 1);
  r = run("state_new.h5", from("known.state"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  r = run("state_older.h5", from("older.state"));
  INFO(r.err);
  REQUIRE(r.code == 0); // the same specimen, sheared the same: bit for bit
  CHECK(last_positions(path("state_older.h5")) == last_positions(path("state_new.h5")));
  // Set here, the key the state does not know is refused, named; nothing written.
  r = run("state_older_set.h5", from("older.state") + " --set protocol.grow_time=0.1s");
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("grow_time") && Contains("prepared by a different scene"));
  CHECK_FALSE(fs::exists(path("state_older_set.h5")));
  // Any other difference is refused still (the line dropped does not open the rest).
  r = run("state_older_bad.h5", from("older.state") + " --set protocol.dry_density=1200");
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("dry_density"));
}
