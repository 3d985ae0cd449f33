// Closed-form checks of the dead-weight wall (a surcharge plate: Wall::mass, Wall::load): on a
// fixed sphere it oscillates harmonically (period 2 pi sqrt(M / k_n), peak overlap 2 F / k_n,
// mean push F over whole periods); on a damped sphere it comes to rest carrying exactly its
// load; a plate too light for the step is refused by name.
#include "solver_helpers.hpp"
#include "interlock/core/error.hpp"

#include <catch2/catch.hpp>

using namespace vh;
using Catch::Matchers::Contains;

namespace {

constexpr double kR = 0.01, kKn = 1e6;

// A floor at z = 0, a sphere of radius kR (mass m) on it, the plate (mass M, load F) touching
// the sphere's top at rest.
Engine plate_on_sphere(double m, double M, double F, double alpha, double dt) {
  Engine e = engine(kKn, kKn, 0, 0.5, dt);
  e.alpha = alpha;
  e.walls.push_back(plane({0, 0, 0, 0}, {0, 0, 1, 0}));
  Wall top = plane({0, 0, 2 * kR, 0}, {0, 0, -1, 0});
  top.name = "top";
  top.mass = M;
  top.load = F;
  e.walls.push_back(top);
  e.p.add({0, 0, kR, 0}, kR, m, 0, -1);
  return e;
}

double push(const Engine& e) { return -dot(e.walls[1].force, e.walls[1].normal); }

} // namespace

TEST_CASE("dead-weight plate on a fixed sphere: harmonic about F / kn, period 2 pi sqrt(M / kn)",
          "[verification][wall]") {
  const double M = 2.0, F = 50, dt = 1e-6;
  const double period = 2 * kPi * std::sqrt(M / kKn); // 8.9 ms
  // The sphere 1e9 times heavier: it does not move (its own contact with the floor is the same
  // spring, but the plate's alone is in the period).
  Engine e = plate_on_sphere(1e9 * M, M, F, 0, dt);
  double peak = 0, t_first = -1, t_last = -1, sum = 0;
  int peaks = 0;
  double prev_v = 0;
  const int steps = static_cast<int>(std::lround(3 * period / dt));
  for (int s = 0; s < steps; ++s) {
    e.step();
    sum += push(e);
    const double ov = 2 * kR - e.walls[1].point.z - (e.p.pos[0].z - kR);
    peak = std::max(peak, ov);
    const double v = e.walls[1].velocity.z; // downward negative: a turn at the lowest point
    if (prev_v < 0 && v >= 0) {
      (t_first < 0 ? t_first : t_last) = e.time;
      ++peaks;
    }
    prev_v = v;
  }
  CHECK(peak == Approx(2 * F / kKn).epsilon(1e-3));
  REQUIRE(peaks == 3);
  CHECK((t_last - t_first) / 2 == Approx(period).epsilon(1e-3));
  CHECK(sum / steps == Approx(F).epsilon(1e-3)); // three whole periods
}

TEST_CASE("dead-weight plate on a damped sphere comes to rest carrying exactly its load",
          "[verification][wall]") {
  const double m = sphere_mass(kR), M = 10 * m, F = 20, dt = 2e-6;
  Engine e = plate_on_sphere(m, M, F, 0.7, dt);
  for (int s = 0; s < 200000; ++s)
    e.step();
  CHECK(push(e) == Approx(F).epsilon(1e-6));
  CHECK(std::abs(e.walls[1].velocity.z) < 1e-9);
  // Two springs in series under F: the plate down by 2 F / kn.
  CHECK(2 * kR - e.walls[1].point.z == Approx(2 * F / kKn).epsilon(1e-6));
  // A servo wall or a plain one does not move by itself: the same scene with mass 0 stays put.
  Engine still = plate_on_sphere(m, 0, F, 0.7, dt);
  for (int s = 0; s < 1000; ++s)
    still.step();
  CHECK(still.walls[1].point.z == 2 * kR);
}

TEST_CASE("a dead-weight plate too light for the step is refused by name", "[verification][wall]") {
  // kn dt^2 = 1e6 * 1e-8 = 1e-2 kg: a 1 g plate would be unstable on its contact.
  Engine e = plate_on_sphere(sphere_mass(kR), 1e-3, 1, 0, 1e-4);
  e.walls[1].point.z -= 1e-5; // touching from the start
  try {
    for (int s = 0; s < 10; ++s)
      e.step();
    FAIL("no error");
  } catch (const interlock::Error& err) {
    CHECK_THAT(err.what(), Contains("wall top") && Contains("mass") && Contains("0.001 kg") && Contains("too light"));
  }
}
