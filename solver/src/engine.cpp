#include "interlock/solver/engine.hpp"

#include "interlock/solver/integrate.hpp"

#include <algorithm>

namespace interlock::solver {

void Engine::rebuild() {
  if (sort && p.size() > 0) {
    double rmax = 0;
    for (const auto& q : p.pos)
      rmax = std::max(rmax, q.w);
    p.permute(spatial_order(p, 2 * rmax + nl.skin));
  }
  nl.build(p, [&](int a, int b) { return p.body[a] >= 0 && p.body[a] == p.body[b]; });
  build_wall_candidates(p, walls, nl.skin);
}

void Engine::step() {
  if (nl.stale(p))
    rebuild();
  std::fill(p.force.begin(), p.force.end(), V4{});
  std::fill(p.torque.begin(), p.torque.end(), V4{});
  for (auto& w : walls)
    w.force = V4{};
  pair_forces(p, nl, table, dt, threads);
  wall_forces(p, walls, table, dt);
  integrate_spheres(p, gravity, dt, alpha);
  for (auto& w : walls)
    w.point = w.point + dt * w.velocity;
  time += dt;
  ++steps;
}

size_t Engine::sphere_contacts() const {
  size_t c = 0;
  for (const auto& h : nl.fs)
    c += h.w != 0;
  return c;
}

double Engine::kinetic_energy() const {
  double e = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.vel[i].w == 0)
      continue;
    e += 0.5 * dot(p.vel[i], p.vel[i]) / p.vel[i].w + 0.5 * dot(p.omega[i], p.omega[i]) / p.omega[i].w;
  }
  return e;
}

} // namespace interlock::solver
