#include "interlock/solver/engine.hpp"

#include "interlock/core/error.hpp"
#include "interlock/solver/integrate.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <omp.h>

namespace interlock::solver {

void Engine::rebuild() {
  if (sort && p.size() > 0) {
    double rmax = 0;
    for (const auto& q : p.pos)
      rmax = std::max(rmax, q.w);
    p.permute(spatial_order(p, 2 * rmax + nl.skin), threads);
  }
  if (bonds_seen_ != bonds_.size())
    refresh_bonded();
  nl.build(p, [&](int a, int b) {
    if (p.body[a] >= 0 && p.body[a] == p.body[b])
      return true;
    if (bonded_.empty())
      return false;
    std::uint32_t x = static_cast<std::uint32_t>(p.id[a]), y = static_cast<std::uint32_t>(p.id[b]);
    if (x > y)
      std::swap(x, y);
    return bonded_.count((static_cast<std::uint64_t>(x) << 32) | y) != 0;
  }, threads, &ranges_);
  build_wall_candidates(p, walls, nl.skin, threads);
  if (blocks_valid_)
    blocks_.place(p);
  clump_members_ = clump_members(p, clumps, clump_memory_order(p, clumps));
}

void Engine::radii_changed() {
  if (blocks_valid_)
    blocks_.constants(p, table, dt);
}

const std::vector<contact::Bond>& Engine::bonds() const {
  if (records_stale_) {
    blocks_.store(bonds_);
    records_stale_ = false;
  }
  return bonds_;
}

std::vector<contact::Bond>& Engine::edit_bonds() {
  bonds();
  blocks_valid_ = false;
  return bonds_;
}

void Engine::refresh_bonded() {
  bonded_.clear();
  for (const auto& b : bonds_)
    if (!b.broken) {
      std::uint32_t x = static_cast<std::uint32_t>(b.a), y = static_cast<std::uint32_t>(b.b);
      if (x > y)
        std::swap(x, y);
      bonded_.insert((static_cast<std::uint64_t>(x) << 32) | y);
    }
  bonds_seen_ = bonds_.size();
}

double Engine::critical_dt(double safety) const {
  std::vector<double> kt(p.size(), 0.0), kr(p.size(), 0.0);
  for (const auto& b : bonds_) { // (constants: current in the records)
    if (b.broken)
      continue;
    const int i = p.index_of[b.a], j = p.index_of[b.b];
    const double ka = (b.kn + b.ks) * b.area, kb = b.ks * b.polar + b.kn * b.inertia;
    for (int s : {i, j}) {
      kt[s] += ka;
      kr[s] += kb + b.ks * b.area * p.pos[s].w * p.pos[s].w;
    }
  }
  std::vector<int> nc(p.size(), 0);
  for (size_t i = 0; i < p.size(); ++i)
    for (int k = nl.start.empty() ? 0 : nl.start[i]; !nl.start.empty() && k < nl.start[i + 1]; ++k)
      if (nl.fs[k].w != 0) {
        ++nc[i];
        ++nc[nl.j[k]];
      }
  auto own = [&](int i) { return contact::stiffness(table.get(p.material[i], p.material[i]), p.pos[i].w, 2 * p.pos[i].w); };
  double dt_min = 1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.vel[i].w == 0 && p.body[i] < 0)
      continue;
    const auto k = own(static_cast<int>(i));
    const double n = std::max(nc[i], 1);
    const double m = 1.0 / p.inv_mass_c[i];
    dt_min = std::min(dt_min, std::sqrt(m / (kt[i] + n * (k.kn + k.ks))));
    if (p.body[i] >= 0)
      continue; // a member turns with its clump (below)
    const double krt = kr[i] + n * k.ks * p.pos[i].w * p.pos[i].w;
    const double I = 0.4 * m * p.pos[i].w * p.pos[i].w;
    if (krt > 0)
      dt_min = std::min(dt_min, std::sqrt(I / krt));
  }
  // A clump turns about each principal axis a with its moment I_a against a member's contacts:
  // the normal force through the member's centre has the lever o_perp (the member's offset
  // from the axis), the shear force at most o_perp + r; a long clump with a thin axis is limited
  // by it, not by its mass.
  for (const auto& c : clumps)
    for (size_t m = 0; m < c.member_id.size(); ++m) {
      const int i = p.index_of[c.member_id[m]];
      const auto k = own(i);
      const double n = std::max(nc[i], 1);
      const V4& o = c.member_body[m];
      const double o2[3] = {o.y * o.y + o.z * o.z, o.x * o.x + o.z * o.z, o.x * o.x + o.y * o.y};
      const double I[3] = {c.inertia.x, c.inertia.y, c.inertia.z};
      for (int a = 0; a < 3; ++a) {
        const double lever = std::sqrt(o2[a]) + o.w;
        const double krt = n * (k.kn * o2[a] + k.ks * lever * lever);
        if (krt > 0 && I[a] > 0)
          dt_min = std::min(dt_min, std::sqrt(I[a] / krt));
      }
    }
  return safety * dt_min;
}

void Engine::move_dead_weight(Wall& w) const {
  // Along the normal: its load towards the spheres, their push back (w.force is on the wall);
  // no damping of its own (local damping would carry part of the load while it rattles: the
  // spheres' mean push would fall short of the load), the spheres' damping settles it.
  const double fd = w.load + dot(w.force, w.normal);
  double vn = dot(w.velocity, w.normal);
  if (w.kn_sum * dt * dt > w.mass)
    fail("wall " + w.name, "mass", fmt::format("{:g} kg", w.mass),
         fmt::format("too light for the step {:g} s on its contacts' stiffness {:g} N/m (needs at least {:g} kg)",
                     dt, w.kn_sum, w.kn_sum * dt * dt));
  vn += dt * fd / w.mass;
  w.velocity = vn * w.normal;
}

void Engine::step() {
  threads = std::max(1, threads); // ([run] threads = 0 is the runner's to share out)
  bool walls_moved = false;
  for (const auto& w : walls) {
    const V4 d = w.point - w.point0;
    walls_moved |= dot(d, d) > 0.25 * nl.skin * nl.skin;
  }
  const bool known = moved_at_ == steps && clumps.empty() && nl.pos0_.size() == p.size();
  if (walls_moved || (known ? moved_ : nl.stale(p, ranges_)) || bonds_seen_ != bonds_.size())
    rebuild();
  nl.balance(threads, ranges_);
  for (auto& w : walls) {
    w.force = V4{};
    w.kn_sum = 0;
  }
  if (bonds_.empty() && ranges_.threads() > 1 && ranges_.size() == static_cast<int>(p.size())) {
    team_step();
  } else {
    pair_forces(p, nl, table, dt, ranges_); // sets the loads; bonds and walls add theirs
    if (!bonds_.empty()) {
      if (!blocks_valid_) { // (the records are current then: edit_bonds and after_load leave them so)
        blocks_.build(p, bonds_, table, dt);
        blocks_valid_ = true;
      }
      const int broke = bond_forces(p, blocks_, bonds_, table, dt, ranges_, buffers);
      records_stale_ = true;
      if (broke > 0) {
        bonds_broken += broke;
        edit_bonds(); // the intact bonds' state into the records, the blocks made again without the broken
        refresh_bonded();
        rebuild(); // the broken pairs become ordinary contacts
      }
    }
    wall_forces(p, walls, table, dt, ranges_, buffers);
    moved_ = integrate_spheres(p, gravity, dt, alpha, ranges_, nl.pos0_.data(), 0.25 * nl.skin * nl.skin);
  }
  if (!clumps.empty()) {
    if (clump_members_.order.size() != clumps.size()) // clumps added since the last rebuild
      clump_members_ = clump_members(p, clumps, clump_memory_order(p, clumps));
    integrate_clumps(p, clumps, clump_members_, gravity, dt, alpha, threads);
  }
  for (auto& w : walls) {
    if (w.servo) {
      // Stress control along the normal: approach while the spheres push less than the target.
      // The gain is capped so that one step's correction is at most half the stress error the
      // wall's contact stiffness gives (PFC's servo rule): a stiff packing does not make it chatter.
      const double stress = -dot(w.force, w.normal) / w.servo_area;
      const double gain = w.kn_sum > 0 ? std::min(w.servo_gain, 0.5 * w.servo_area / (w.kn_sum * dt)) : w.servo_gain;
      const double vn = std::clamp(gain * (w.servo_target - stress), -w.servo_max_speed, w.servo_max_speed);
      w.velocity = vn * w.normal;
    } else if (w.dead_weight()) {
      move_dead_weight(w);
    }
    if (w.velocity.x != 0 || w.velocity.y != 0 || w.velocity.z != 0) // (a wall at rest keeps its line clean for the other cores)
      w.point = w.point + dt * w.velocity;
  }
  time += dt;
  ++steps;
  moved_at_ = steps;
}

void Engine::team_step() {
  // Each thread loads and moves only its own range's spheres, so one team does the pairs, the
  // walls and the integration; a thread moves its spheres once the threads that read them have
  // (the rows before its block, the boundary passes after it; PairTeam::wait_to_move). The same
  // numbers as the loops one by one.
  const int nt = ranges_.threads();
  const auto& cut = ranges_.cut;
  PairTeam pairs(p, nl, table, dt, ranges_);
  wall_loads_open(walls, buffers);
  // Each thread's wall sums carried on from the previous thread's (the one-thread order), after
  // its integration: by then the previous one has long been done with its walls.
  const size_t nw = walls.size();
  buffers.wall_sum.assign(nw * nt, V4{});
  std::vector<std::atomic<int>> carried(nt);
  ranges_.busy.assign(nt, 0.0);
  ranges_.work.assign(nt, 0.0);
  const double lim2 = 0.25 * nl.skin * nl.skin;
  int moved = 0;
#pragma omp parallel num_threads(nt)
  {
    if (omp_get_num_threads() != nt) { // a smaller team (nested, limited): one thread does all
#pragma omp single
      {
        pairs.all();
        wall_loads(p, walls, table, dt, 0, static_cast<int>(p.size()), buffers);
        moved = integrate_range(p, gravity, dt, alpha, 0, static_cast<int>(p.size()), nl.pos0_.data(), lim2);
        wall_loads_carry(walls, buffers, 0, static_cast<int>(p.size()), nullptr, buffers.wall_sum.data() + nw * (nt - 1));
      }
    } else {
      const int q = omp_get_thread_num();
      const double t0 = omp_get_wtime();
      pairs.block(q);
      wall_loads(p, walls, table, dt, cut[q], cut[q + 1], buffers);
      ranges_.record(q, omp_get_wtime() - t0, nl.start[cut[q + 1]] - nl.start[cut[q]]);
      // The spheres no other thread reads first, claiming the lines of those they read; then,
      // once the readers are done, those.
      int below, above;
      pairs.shared(q, below, above);
      const int mid = below + std::max(0, above - below) / 2;
      bool far = integrate_claiming(p, gravity, dt, alpha, below, mid, cut[q], below, nl.pos0_.data(), lim2);
      far |= integrate_claiming(p, gravity, dt, alpha, mid, std::max(mid, above), above, cut[q + 1], nl.pos0_.data(), lim2);
      pairs.wait_to_move(q);
      far |= integrate_range(p, gravity, dt, alpha, cut[q], below, nl.pos0_.data(), lim2);
      far |= integrate_range(p, gravity, dt, alpha, std::max(below, above), cut[q + 1], nl.pos0_.data(), lim2);
      if (far) {
#pragma omp atomic write
        moved = 1;
      }
      if (q > 0)
        wait_for(carried[q - 1], 1);
      V4* sums = buffers.wall_sum.data(); // (no walls: an empty array, nothing read or written)
      wall_loads_carry(walls, buffers, cut[q], cut[q + 1], q > 0 ? sums + nw * (q - 1) : nullptr, sums + nw * q);
      carried[q].store(1, std::memory_order_release);
    }
  }
  moved_ = moved != 0;
  wall_loads_apply(walls, buffers.wall_sum.data() + nw * (nt - 1));
}

size_t Engine::sphere_contacts() const {
  size_t c = 0;
  for (const auto& h : nl.fs)
    c += h.w != 0;
  return c;
}

double Engine::unbalanced_force_ratio() const {
  // Bodies without contact (rattlers) are left out of the means; if more than a tenth of the
  // bodies touch nothing while pushed (still falling), the state is not an equilibrium: 1.
  double net = 0, con = 0;
  size_t bodies = 0, loose = 0;
  auto body = [&](const V4& f_net, double f_con) {
    ++bodies;
    if (f_con > 0) {
      net += norm(f_net);
      con += f_con;
    } else if (norm(f_net) > 0) {
      ++loose;
    }
  };
  for (size_t i = 0; i < p.size(); ++i)
    if (p.vel[i].w != 0)
      body(p.force[i] + p.fext[i] + (1.0 / p.vel[i].w) * gravity, norm(p.force[i]));
  for (const auto& c : clumps) { // a clump is one body: its net force against its members' contacts
    V4 f = c.mass * gravity;
    double fc = 0;
    for (int id : c.member_id) {
      const int i = p.index_of[id];
      f = f + p.force[i] + p.fext[i];
      fc += norm(p.force[i]);
    }
    body(f, fc);
  }
  if (loose * 10 > bodies || (con == 0 && loose > 0))
    return 1;
  return con > 0 ? net / con : 0;
}

double Engine::kinetic_energy() const {
  double e = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.vel[i].w == 0)
      continue;
    e += 0.5 * dot(p.vel[i], p.vel[i]) / p.vel[i].w + 0.5 * dot(p.omega[i], p.omega[i]) / p.omega[i].w;
  }
  for (const auto& c : clumps)
    e += c.kinetic_energy();
  return e;
}

} // namespace interlock::solver
