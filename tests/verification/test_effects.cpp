// The candidate effects of the diagnose workflow (solver/effects.hpp): the two new bond terms
// against closed forms, and each registry row changing exactly the part of the model it names.
#include "interlock/solver/effects.hpp"
#include "interlock/solver/scene.hpp"
#include "interlock/solver/setup.hpp"
#include "../unit/cli_helpers.hpp"
#include "protocol_helpers.hpp"
#include "solver_helpers.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace vh;
using Catch::Matchers::Contains;

namespace {
constexpr double R = 1e-3, E = 1e8;

contact::BondLaw law_with(double tau_v, double prestrain) {
  contact::BondLaw l;
  l.emod = E;
  l.kappa = 1;
  l.tau_v = tau_v;
  l.prestrain = prestrain;
  return l;
}
} // namespace

TEST_CASE("viscous bond: the Maxwell arm at a constant strain rate, F_v = k A d0 tau eps_dot (1 - e^-t/tau)",
          "[verification][bond][effects]") {
  const double tau = 2e-3, dt = 1e-6, rate = 1.0; // 1/s
  Engine e = engine(1e3, 1e3, 0, 0.5, dt);
  e.p.add({0, 0, 0, 0}, R, sphere_mass(R), 0, -1, Particles::kFixed);
  e.p.add({2 * R, 0, 0, 0}, R, sphere_mass(R), 0, -1, Particles::kFixed);
  e.edit_bonds().push_back(contact::make_bond(0, 1, R, R, 2 * R, law_with(tau, 0)));
  e.p.vel[1].x = 2 * R * rate;
  const double kA = E / (2 * R) * kPi * R * R; // k_n A
  double t = 0;
  for (double until : {0.5 * tau, tau, 3 * tau, 10 * tau}) {
    while (t < until - 0.5 * dt)
      e.step(), t += dt;
    const double want = kA * 2 * R * rate * tau * (1 - std::exp(-t / tau));
    INFO("t/tau " << t / tau);
    CHECK(e.bonds()[0].fv == Approx(want).epsilon(2e-3));
    CHECK(e.bonds()[0].fn == Approx(kA * 2 * R * rate * t).epsilon(2e-3)); // the elastic part unchanged
  }
}

TEST_CASE("prestrained bond: the force of eps0 at formation, and no viscous force at rest", "[verification][bond][effects]") {
  const auto b = contact::make_bond(0, 1, R, R, 2 * R, law_with(0, 0.004));
  CHECK(b.fn == Approx(E / (2 * R) * kPi * R * R * 0.004 * 2 * R).epsilon(1e-12));
  CHECK(contact::make_bond(0, 1, R, R, 2 * R, law_with(0, 0)).fn == 0);
  CHECK(b.fv == 0);
}

TEST_CASE("effects registry: every row off at its default, params declared in [effects]", "[effects]") {
  interlock::ParamSet p;
  declare_effects(p);
  CHECK(effects().size() >= 6);
  for (const auto& r : effects()) {
    bool on = true;
    const auto v = effect_values(r, p, &on);
    INFO(r.name);
    CHECK_FALSE(on);
    CHECK(v.size() == r.params.size());
    CHECK((r.on_grid != nullptr || r.on_contacts != nullptr));
  }
  CHECK_THROWS_WITH(find_effect("viscous", "test"), Contains("unknown effect") && Contains("bond_viscosity"));
}

TEST_CASE("effects change exactly their part of the model: grid bonds, aggregate, grid-aggregate and wall pairs",
          "[effects]") {
  const auto grid = preset_grid("seed000-biaxial65", "fx_grid.h5", "1", "1");
  const std::string head = "[material.grid]\ndensity = 972\n[material.agg]\ndensity = 2650\n[material.steel]\n"
                           "density = 7800\n[contact.default]\nemod = \"3.52e4 MPa\"\nmu = 0.4\n"
                           "[wall.floor]\npoint = \"0 0 -0.1\"\nnormal = \"0 0 1\"\nmaterial = \"steel\"\n"
                           "[spheres.a]\ncount = 2\nradius = \"5 mm\"\nregion_lo = \"0 0 0\"\nregion_hi = \"0.1 0.1 0.1\"\n"
                           "[grid.g]\nfile = \"" + grid + "\"\n";
  auto setup = [&](const std::string& fx) { return build_setup(parse_scene(head + fx, "fx.toml")); };
  const Setup base = setup("");
  const int g = base.material_id("grid", ""), a = base.material_id("agg", ""), w = base.material_id("steel", "");
  const auto& bt = base.engine.table;
  SECTION("off: the scene as written") {
    CHECK(bt.get(a, a).rolling == 0);
    CHECK(bt.get(g, a).mu == Approx(0.4));
    CHECK(base.engine.bonds().front().law.tau_v == 0);
  }
  SECTION("rolling resistance on aggregate pairs only") {
    const auto s = setup("[effects]\nrolling_mu = 0.2\n");
    CHECK(s.engine.table.get(a, a).rolling == 1);
    CHECK(s.engine.table.get(a, a).mu_r == Approx(0.2));
    CHECK(s.engine.table.get(g, a).rolling == 0);
    CHECK(s.engine.table.get(w, a).rolling == 0);
  }
  SECTION("grid friction ratio on grid-aggregate pairs only") {
    const auto s = setup("[effects]\ngrid_friction_ratio = 1.5\n");
    CHECK(s.engine.table.get(g, a).mu == Approx(0.6));
    CHECK(s.engine.table.get(a, a).mu == Approx(0.4));
    CHECK(s.engine.table.get(g, g).mu == Approx(0.4));
  }
  SECTION("wall friction on wall pairs only") {
    const auto s = setup("[effects]\nwall_friction = 0.3\n");
    CHECK(s.engine.table.get(w, a).mu == Approx(0.3));
    CHECK(s.engine.table.get(w, g).mu == Approx(0.3));
    CHECK(s.engine.table.get(a, a).mu == Approx(0.4));
  }
  SECTION("bond effects on every bond of the grid") {
    const auto s = setup("[effects]\nsoftening_lambda = 0.5\nsoftening_onset = 0.01\nbond_strength = 0.03\n"
                         "bond_viscosity = \"2 ms\"\nbond_prestrain = 0.001\n");
    REQUIRE(s.engine.bonds().size() == base.engine.bonds().size());
    for (size_t k = 0; k < s.engine.bonds().size(); ++k) {
      const auto& l = s.engine.bonds()[k].law;
      const auto& l0 = base.engine.bonds()[k].law;
      const bool rib = s.engine.bonds()[k].cls <= 2;
      CHECK(l.l2 == (rib ? 0.5 : l0.l2));
      CHECK(l.eps1 == (rib ? 0.01 : l0.eps1));
      CHECK(l.sigma_c == Approx(0.03 * l0.emod));
      CHECK(l.tau_v == Approx(2e-3));
      CHECK(s.engine.bonds()[k].fn == Approx(0.001 * s.engine.bonds()[k].kn * s.engine.bonds()[k].area * s.engine.bonds()[k].d0));
    }
  }
  SECTION("bond modulus scale (the calibration parameter)") {
    auto sc = parse_scene(head, "fx.toml");
    sc.set("grid.g.bond_emod_scale=1.25");
    const auto s = build_setup(sc);
    CHECK(s.engine.bonds().front().law.emod == Approx(1.25 * base.engine.bonds().front().law.emod));
  }
}

TEST_CASE("solver: an unknown or out-of-range effect key is one line naming it", "[effects][cli]") {
  const auto path = cli_dir() / "fx_bad.toml";
  std::ofstream(path) << "[material.a]\n[contact.default]\nkn = 1e5\nks = 1e5\nform = \"direct\"\n"
                      << "[spheres.s]\ncount = 1\nregion_lo = \"0 0 0\"\nregion_hi = \"0.1 0.1 0.1\"\n"
                      << "[effects]\nrolling_muu = 0.1\n";
  const auto out = cli_dir() / "fx_bad.h5";
  auto r = solver(path.string() + " -o " + out.string() + " -q");
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("rolling_muu"));
  CHECK(lines(r.err) == 1);
  CHECK_FALSE(std::filesystem::exists(out));
  r = solver(path.string() + " -o " + out.string() + " -q --set effects.rolling_mu=-1");
  CHECK(r.code != 0);
  CHECK(lines(r.err) == 1);
}
