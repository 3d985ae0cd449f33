// Parallel bonds against closed forms: a chain in tension, a cantilever (Euler-Bernoulli), the
// softening table's piecewise force-strain curve, breakage at the strength, and a generated
// grid that is stress-free when loaded.
#include "interlock/gridgen/generate.hpp"
#include "interlock/solver/bodies/grid.hpp"
#include "solver_helpers.hpp"

#include <catch2/catch.hpp>

using namespace vh;

namespace {

constexpr double R = 1e-3;   // sphere radius
constexpr double E = 1e8;    // bond modulus, Pa

// n + 1 touching spheres along x; sphere 0 fixed (no translation, no rotation).
Engine chain(int n, const contact::BondLaw& law, double alpha) {
  Engine e = engine(1e3, 1e3, 0, 0.5, 1);
  e.alpha = alpha;
  for (int k = 0; k <= n; ++k)
    e.p.add({2 * R * k, 0, 0, 0}, R, sphere_mass(R), 0, -1, k == 0 ? Particles::kFixed : 0);
  for (int k = 0; k < n; ++k)
    e.edit_bonds().push_back(contact::make_bond(k, k + 1, R, R, 2 * R, law));
  e.dt = e.critical_dt(0.5);
  return e;
}

contact::BondLaw linear_law(double kappa = 1) {
  contact::BondLaw l;
  l.emod = E;
  l.kappa = kappa;
  return l;
}

void settle(Engine& e, long max_steps, double tol) {
  V4 last{};
  for (long s = 0; s < max_steps; ++s) {
    e.step();
    if (s % 2000 == 0) {
      const V4 now = e.p.pos[e.p.index_of[static_cast<int>(e.p.size()) - 1]];
      if (s > 0 && norm(now - last) < tol)
        return;
      last = now;
    }
  }
}

} // namespace

TEST_CASE("bonded chain in tension: k = kn_bar A_bar / n", "[verification][bond]") {
  const int n = 8;
  Engine e = chain(n, linear_law(), 0.7);
  const double F = 0.5;
  e.p.fext[e.p.index_of[n]].x = F;
  settle(e, 400000, 1e-13);
  const double kbond = E * kPi * R * R / (2 * R); // E* A / L
  const double elong = e.p.pos[e.p.index_of[n]].x - 2 * R * n;
  CHECK(elong == Approx(F / (kbond / n)).epsilon(1e-3));
  for (const auto& b : e.bonds())
    CHECK(b.fn == Approx(F).epsilon(1e-3));
}

TEST_CASE("bonded cantilever: tip deflection against Euler-Bernoulli", "[verification][bond]") {
  const int n = 10;
  Engine e = chain(n, linear_law(), 0.7);
  const double P = 1e-3;
  e.p.fext[e.p.index_of[n]].z = -P;
  settle(e, 2000000, 1e-14);
  const double I = kPi * R * R * R * R / 4, h = 2 * R, L = n * h;
  const double tip = -e.p.pos[e.p.index_of[n]].z;
  // Discrete chain of bending springs: P h^3 (n^3/3 - n/12) / (E I) = P L^3/(3 E I) (1 - 1/(4 n^2)).
  const double discrete = P * h * h * h * (n * n * n / 3.0 - n / 12.0) / (E * I);
  const double euler_bernoulli = P * L * L * L / (3 * E * I);
  CHECK(tip == Approx(discrete).epsilon(0.01));
  CHECK(tip == Approx(euler_bernoulli).epsilon(0.01));
}

TEST_CASE("softening table: piecewise force-strain curve of a bonded pair (tangent form)",
          "[verification][bond]") {
  contact::BondLaw law = linear_law();
  law.eps1 = 0.02;
  law.eps2 = 0.05;
  law.l1 = 1.0;
  law.l2 = 0.7;
  law.l3 = 0.4;
  Engine e = engine(1e3, 1e3, 0, 0.5, 1e-6);
  e.p.add({0, 0, 0, 0}, R, sphere_mass(R), 0, -1, Particles::kFixed);
  e.p.add({2 * R, 0, 0, 0}, R, sphere_mass(R), 0, -1, Particles::kFixed);
  e.edit_bonds().push_back(contact::make_bond(0, 1, R, R, 2 * R, law));
  const double v = 2 * R * 1e-2; // 1 % strain per second (1e-8 per step)
  e.p.vel[1].x = v;
  const double k = E * kPi * R * R / (2 * R) * 2 * R; // k_n A d0: force per unit strain
  auto expected = [&](double eps) {
    if (eps <= 0.02)
      return k * eps;
    if (eps <= 0.05)
      return k * (0.02 + 0.7 * (eps - 0.02));
    return k * (0.02 + 0.7 * 0.03 + 0.4 * (eps - 0.05));
  };
  for (double target : {0.01, 0.02, 0.035, 0.05, 0.07, 0.09}) {
    while (e.bonds()[0].strain() < target - 1e-12)
      e.step();
    INFO("strain " << target);
    CHECK(e.bonds()[0].fn == Approx(expected(e.bonds()[0].strain())).epsilon(2e-3));
  }
}

TEST_CASE("a bond breaks at its tensile strength and the pair then only touches", "[verification][bond]") {
  contact::BondLaw law = linear_law();
  law.sigma_c = 2e6; // Pa: breaks at eps = sigma_c / E (pure tension)
  Engine e = engine(1e3, 1e3, 0, 0.5, 1e-6);
  e.p.add({0, 0, 0, 0}, R, sphere_mass(R), 0, -1, Particles::kFixed);
  e.p.add({2 * R, 0, 0, 0}, R, sphere_mass(R), 0, -1, Particles::kFixed);
  e.edit_bonds().push_back(contact::make_bond(0, 1, R, R, 2 * R, law));
  e.p.vel[1].x = 2 * R * 10; // 1 % strain per millisecond: 1e-5 per step
  double eps_break = -1;
  for (int s = 0; s < 10000 && eps_break < 0; ++s) {
    const double before = e.bonds()[0].strain();
    e.step();
    if (e.bonds()[0].broken)
      eps_break = before;
  }
  CHECK(e.bonds_broken == 1);
  CHECK(eps_break == Approx(2e6 / E).epsilon(2e-3));
}

TEST_CASE("a generated grid is stress-free when loaded (reference distances)", "[verification][bond]") {
  interlock::ParamSet ps;
  interlock::gridgen::declare_grid_params(ps);
  ps.set("apertures-md", "2", "t");
  ps.set("apertures-cmd", "2", "t");
  ps.set("layers", "2", "t");
  const auto spec = interlock::gridgen::generate(interlock::gridgen::grid_spec(ps));
  Engine e = engine(1e4, 1e4, 0, 0.4, 1);
  add_grid(e, spec, GridPlacement{});
  CHECK(e.bonds().size() == spec.bonds.size());
  e.dt = e.critical_dt(0.5);
  for (int s = 0; s < 50; ++s)
    e.step();
  double vmax = 0;
  for (size_t i = 0; i < e.p.size(); ++i)
    vmax = std::max(vmax, norm(e.p.vel[i]));
  CHECK(vmax < 1e-12);
  CHECK(e.sphere_contacts() == 0); // overlapping rib neighbours are bonded, not in contact
}
