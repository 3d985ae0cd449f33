// Threads and their ranges change only the time: the pair loop, the bonds and the walls give
// every sphere's loads, every history and every wall reaction bit for bit as one thread does, for
// any number of ranges and any cut between them (the cuts follow the threads' measured speeds).
#include "solver_helpers.hpp"

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <random>

namespace {

using namespace interlock::solver;

template <class A, class B> bool same_bits(const std::vector<V4, A>& a, const std::vector<V4, B>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(V4)) == 0;
}

// 4,096 spheres of two materials (one pair with rolling resistance) on a jittered lattice in a
// box, radii such that about half the neighbours overlap, thrown with random velocities and
// spins under gravity, stepped on one thread until the histories have built up; enough wall
// candidates that the wall loop uses its threads.
Engine lattice() {
  Engine e = vh::engine(2e4, 1e4, 20, 0.5, 2e-5);
  e.gravity = V4{0, 0, -9.81, 0};
  e.sort = true;
  e.nl.skin = 5e-4;
  e.table.resize(2);
  contact::LinearParams c;
  c.kn = 2e4, c.ks = 1e4, c.gamma_n = 20, c.mu = 0.5;
  e.table.set(0, 0, c);
  e.table.set(0, 1, c);
  c.rolling = 1, c.mu_r = 0.1;
  e.table.set(1, 1, c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const int m = 16;
  const double h = 0.004, L = m * h;
  for (int x = 0; x < m; ++x)
    for (int y = 0; y < m; ++y)
      for (int z = 0; z < m; ++z) {
        const double r = 0.00205 + 0.0001 * u(rng);
        const int i = static_cast<int>(e.p.size());
        e.p.add({(x + 0.5) * h + 1e-4 * u(rng), (y + 0.5) * h + 1e-4 * u(rng), (z + 0.5) * h, 0}, r,
                vh::sphere_mass(r), (x + y + z) % 2, -1);
        e.p.vel[i] = V4{0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng), e.p.vel[i].w};
        e.p.omega[i] = V4{20 * u(rng), 20 * u(rng), 20 * u(rng), e.p.omega[i].w};
      }
  e.walls.push_back(vh::plane({0, 0, 0, 0}, {0, 0, 1, 0}));
  e.walls.push_back(vh::plane({0, 0, 0, 0}, {1, 0, 0, 0}));
  e.walls.push_back(vh::plane({L, 0, 0, 0}, {-1, 0, 0, 0}));
  e.walls.push_back(vh::plane({0, 0, 0, 0}, {0, 1, 0, 0}));
  e.walls.push_back(vh::plane({0, L, 0, 0}, {0, -1, 0, 0}));
  e.alpha = 0.3;
  return e;
}

Engine pile() {
  Engine e = lattice();
  for (int s = 0; s < 300; ++s)
    e.step();
  return e;
}

struct Loads {
  StateArray<V4> force, torque, fs, mr;
  std::vector<V4> walls;
};

Loads loads(Engine e, const std::vector<int>& cut) {
  ThreadRanges r;
  r.cut = cut;
  ThreadBuffers tb;
  for (auto& w : e.walls)
    w.force = V4{};
  pair_forces(e.p, e.nl, e.table, e.dt, r);
  wall_forces(e.p, e.walls, e.table, e.dt, r, tb);
  Loads l{e.p.force, e.p.torque, e.nl.fs, e.nl.mr, {}};
  for (const auto& w : e.walls)
    l.walls.push_back(V4{w.force.x, w.force.y, w.force.z, w.kn_sum});
  return l;
}

void check_same(const Loads& a, const Loads& b) {
  CHECK(same_bits(a.force, b.force));
  CHECK(same_bits(a.torque, b.torque));
  CHECK(same_bits(a.fs, b.fs));
  CHECK(same_bits(a.mr, b.mr));
  CHECK(same_bits(a.walls, b.walls));
}

} // namespace

TEST_CASE("threads and their cuts change nothing: pair and wall loads bit for bit as one thread's",
          "[verification][solver]") {
  const Engine e = pile();
  const int n = static_cast<int>(e.p.size());
  REQUIRE(e.sphere_contacts() > 1000);
  size_t candidates = 0;
  for (const auto& w : e.walls)
    candidates += w.cand.size();
  REQUIRE(candidates > 1024); // the wall loop's threaded path
  size_t rolling = 0;
  for (const auto& m : e.nl.mr)
    rolling += m.x != 0 || m.y != 0 || m.z != 0;
  REQUIRE(rolling > 50);
  const Loads one = loads(e, {0, n});
  for (const std::vector<int>& cut : std::vector<std::vector<int>>{
           {0, n / 2, n}, {0, 7, n}, {0, n - 3, n}, {0, 900, 900, n}, {0, 500, 1333, 2480, n}}) {
    INFO("cut " << cut[1] << " of " << n << " in " << cut.size() - 1 << " ranges");
    check_same(loads(e, cut), one);
  }
  // A changed load must show: the check can fail.
  Engine moved = e;
  int touching = n / 2;
  while (touching < n && (e.nl.start[touching] == e.nl.start[touching + 1] || e.nl.fs[e.nl.start[touching]].w == 0))
    ++touching;
  REQUIRE(touching < n);
  moved.p.pos[touching].x += 1e-6;
  CHECK_FALSE(same_bits(loads(moved, {0, n / 2, n}).force, one.force));
}

TEST_CASE("the pair loop's path for states beyond the caches gives the same loads bit for bit",
          "[verification][solver]") {
  const Engine e = pile();
  const int n = static_cast<int>(e.p.size());
  const Loads near = loads(e, {0, n});
  struct Threshold { // far_state_bytes set while it lives
    std::size_t keep = far_state_bytes;
    explicit Threshold(std::size_t bytes) { far_state_bytes = bytes; }
    ~Threshold() { far_state_bytes = keep; }
  };
  const Threshold all_far(0);
  Engine dirty = e; // loads left over: the streaming clear must remove them
  for (int i = 0; i < n; ++i)
    dirty.p.force[i] = dirty.p.torque[i] = V4{1e9, -1e9, 1e9, 0};
  for (const std::vector<int>& cut : std::vector<std::vector<int>>{{0, n}, {0, n / 2, n}}) {
    INFO(cut.size() - 1 << " ranges");
    check_same(loads(dirty, cut), near);
  }
  Engine a = e, b = e; // and over steps, with rebuilds
  for (int s = 0; s < 200; ++s)
    a.step();
  {
    const Threshold none_far(std::size_t{1} << 40);
    for (int s = 0; s < 200; ++s)
      b.step();
  }
  CHECK(a.nl.builds > e.nl.builds);
  CHECK(same_bits(a.p.pos, b.p.pos));
  CHECK(same_bits(a.p.omega, b.p.omega));
}

TEST_CASE("state arrays of 2 MB and more lie on whole 2 MB pages and keep their values",
          "[verification][solver]") {
  StateArray<V4> small(100), big;
  CHECK(reinterpret_cast<std::uintptr_t>(small.data()) % alignof(V4) == 0);
  for (int i = 0; i < 100000; ++i) // grows through both kinds of block
    big.push_back(V4{double(i), 0, 0, -double(i)});
  CHECK(reinterpret_cast<std::uintptr_t>(big.data()) % state_pages::kPage == 0);
  StateArray<V4> copy = big;
  copy.resize(200000);
  bool same = true;
  for (int i = 0; i < 100000; ++i)
    same = same && copy[i].x == i && copy[i].w == -i && big[i].x == i;
  CHECK(same);
  CHECK(copy[150000].x == 0);
  CHECK(reinterpret_cast<std::uintptr_t>(copy.data()) % state_pages::kPage == 0);
}

TEST_CASE("a pile stepped on one and on three threads ends in the same state bit for bit",
          "[verification][solver]") {
  Engine a = pile(), b = a;
  a.threads = 1;
  b.threads = 3;
  for (int s = 0; s < 500; ++s) {
    a.step();
    b.step();
  }
  CHECK(a.nl.builds == b.nl.builds);
  CHECK(same_bits(a.p.pos, b.p.pos));
  CHECK(same_bits(a.p.vel, b.p.vel));
  CHECK(same_bits(a.p.omega, b.p.omega));
}

TEST_CASE("the skin check done in the integration rebuilds the list exactly when a check of the "
          "positions before the step would", "[verification][solver]") {
  for (int threads : {1, 2}) {
    INFO(threads << " threads");
    Engine e = pile();
    e.threads = threads;
    int rebuilt = 0, kept = 0;
    for (int s = 0; s < 400; ++s) {
      const bool stale = e.nl.stale(e.p, ThreadRanges{}); // one range over all spheres
      const int builds = e.nl.builds;
      e.step();
      CHECK((e.nl.builds > builds) == stale);
      (e.nl.builds > builds ? rebuilt : kept) += 1;
    }
    CHECK(rebuilt >= 3); // the pile moves: the check is tried both ways
    CHECK(kept > 100);
  }
}

// The lattice with each sphere bonded to its neighbours along z (weak bonds: the throw breaks a
// part); with `two_laws`, every third bond softens in tension (another row of the bond blocks).
Engine bonded_lattice(bool two_laws) {
  Engine a = lattice();
  contact::BondLaw law;
  law.emod = 1e6;
  law.sigma_c = law.tau_c = 6e4;
  contact::BondLaw soft = law;
  soft.l2 = 0.5, soft.l3 = 0.2;
  const int m = 16;
  auto& bonds = a.edit_bonds();
  for (int k = 0; k < m * m * m; ++k)
    if (k % m + 1 < m) {
      const V4 d = a.p.pos[k + 1] - a.p.pos[k];
      const auto& l = two_laws && bonds.size() % 3 == 0 ? soft : law;
      bonds.push_back(contact::make_bond(k, k + 1, a.p.pos[k].w, a.p.pos[k + 1].w, std::sqrt(dot(d, d)), l));
    }
  return a;
}

TEST_CASE("a bonded lattice breaking on one and on three threads ends in the same state bit for bit",
          "[verification][solver]") {
  Engine a = bonded_lattice(false);
  Engine b = a;
  a.threads = 1;
  b.threads = 3;
  for (int s = 0; s < 600; ++s) {
    a.step();
    b.step();
  }
  INFO("bonds broken " << a.bonds_broken << " of " << a.bond_count());
  CHECK(a.bonds_broken > 10);
  CHECK(a.bonds_broken < static_cast<int>(a.bond_count()) / 2);
  CHECK(a.bonds_broken == b.bonds_broken);
  CHECK(same_bits(a.p.pos, b.p.pos));
  CHECK(same_bits(a.p.vel, b.p.vel));
  CHECK(same_bits(a.p.omega, b.p.omega));
}

TEST_CASE("the bond blocks change nothing: made again from the records at every step, the same state bit for bit",
          "[verification][solver]") {
  // The engine keeps the bonds' state in blocks between steps and writes the records when they
  // are read; b writes and remakes them at every step (edit_bonds), so a field that the blocks
  // did not carry to the records or back would part the runs.
  Engine a = bonded_lattice(true);
  Engine b = a;
  for (int s = 0; s < 600; ++s) {
    a.step();
    b.step();
    b.edit_bonds();
  }
  INFO("bonds broken " << a.bonds_broken << " of " << a.bond_count());
  CHECK(a.bonds_broken > 10);
  CHECK(a.bonds_broken == b.bonds_broken);
  CHECK(same_bits(a.p.pos, b.p.pos));
  CHECK(same_bits(a.p.vel, b.p.vel));
  CHECK(same_bits(a.p.omega, b.p.omega));
  const auto &ra = a.bonds(), &rb = b.bonds();
  REQUIRE(ra.size() == rb.size());
  int differ = 0, loaded = 0;
  for (size_t k = 0; k < ra.size(); ++k) {
    const auto &x = ra[k], &y = rb[k];
    const double u[] = {x.fn, x.mt, x.fv, x.last_distance, x.fs.x, x.fs.y, x.fs.z, x.mb.x, x.mb.y, x.mb.z,
                        x.contact_fs.x, x.contact_fs.y, x.contact_fs.z};
    const double v[] = {y.fn, y.mt, y.fv, y.last_distance, y.fs.x, y.fs.y, y.fs.z, y.mb.x, y.mb.y, y.mb.z,
                        y.contact_fs.x, y.contact_fs.y, y.contact_fs.z};
    differ += x.broken != y.broken || std::memcmp(u, v, sizeof u) != 0;
    loaded += !x.broken && x.fn != 0 && x.last_distance != x.d0;
  }
  CHECK(differ == 0);
  CHECK(loaded > 100); // the records carry the steps' state, not their state at formation
}

TEST_CASE("the cuts follow the threads' speeds, but stay while the shares drift by less than the hold",
          "[verification][solver]") {
  // 1,000 spheres of four entries each; two threads.
  NeighborList nl;
  nl.start.resize(1001);
  for (int i = 0; i <= 1000; ++i)
    nl.start[i] = 4 * i;
  ThreadRanges r;
  nl.balance(2, r);
  REQUIRE(r.cut == std::vector<int>{0, 500, 1000}); // no speeds yet: equal work
  // The first thread 0.4 % of the work the faster (a share of 0.501: 2,004 entries where the cut
  // gives 2,000, within the hold of 20): the cut stays, its spheres' lines with their core.
  r.busy.clear(), r.work.clear();
  r.rate = {1.004, 0.996};
  nl.balance(2, r);
  CHECK(r.cut == std::vector<int>{0, 500, 1000});
  // 2 % faster (2,040 entries): the cut moves to the speeds' share.
  r.rate = {1.02, 0.98};
  nl.balance(2, r);
  CHECK(r.cut == std::vector<int>{0, 510, 1000});
  // Measured speeds move it the same way (smoothed: 0.95 of the old rate, 0.05 of the new).
  r.rate = {1, 1};
  r.busy = {1, 1};
  r.work = {1.8, 0.2};
  nl.balance(2, r);
  CHECK(r.rate[0] == Approx(1.04));
  CHECK(r.cut == std::vector<int>{0, 520, 1000});
  // Another count of threads or spheres: cut afresh.
  nl.balance(3, r);
  CHECK(r.cut.size() == 4);
}

TEST_CASE("the spatial order: by cell, a clump's members together in their centre's cell, each "
          "cell's clumps by clump then free spheres by index, whether the cells are many or few",
          "[verification][solver]") {
  // The order the rebuild's counting sorts must give: the sort of (cell, group) keys.
  auto reference = [](const Particles& p, double cell) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    std::vector<V4> c;
    for (size_t i = 0; i < p.size(); ++i) {
      const double x[3] = {p.pos[i].x, p.pos[i].y, p.pos[i].z};
      for (int k = 0; k < 3; ++k)
        lo[k] = std::min(lo[k], x[k]), hi[k] = std::max(hi[k], x[k]);
      if (p.body[i] >= 0) {
        c.resize(std::max(c.size(), static_cast<size_t>(p.body[i]) + 1));
        V4& m = c[p.body[i]];
        m = {m.x + p.pos[i].x, m.y + p.pos[i].y, m.z + p.pos[i].z, m.w + 1};
      }
    }
    long dim[3];
    for (int k = 0; k < 3; ++k)
      dim[k] = static_cast<long>((hi[k] - lo[k]) / cell) + 1;
    std::vector<std::pair<std::pair<long, std::uint64_t>, std::int32_t>> key;
    for (size_t i = 0; i < p.size(); ++i) {
      V4 q = p.pos[i];
      std::uint64_t group = (std::uint64_t{1} << 63) | i;
      if (p.body[i] >= 0) {
        const V4& m = c[p.body[i]];
        q = {m.x / m.w, m.y / m.w, m.z / m.w, 0};
        group = (static_cast<std::uint64_t>(p.body[i]) << 32) | i;
      }
      const double x[3] = {q.x, q.y, q.z};
      long at[3];
      for (int k = 0; k < 3; ++k)
        at[k] = std::clamp(static_cast<long>((x[k] - lo[k]) / cell), 0L, dim[k] - 1);
      key.push_back({{(at[2] * dim[1] + at[1]) * dim[0] + at[0], group}, static_cast<std::int32_t>(i)});
    }
    std::sort(key.begin(), key.end());
    std::vector<std::int32_t> order;
    for (const auto& k : key)
      order.push_back(k.second);
    return order;
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (const double spread : {0.05, 50.0}) { // a packed box (a count per cell), two far groups (a sort)
    INFO("spread " << spread << " m");
    Particles p;
    for (int i = 0; i < 3000; ++i) {
      const double far = i % 2 ? spread : 0;
      const int body = i < 1200 ? (i * 7919) % 150 : -1; // members scattered over the indices
      p.add({far + 0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng), 0}, 0.001, 1e-5, 0, body);
    }
    const auto order = spatial_order(p, 0.004);
    CHECK(order == reference(p, 0.004));
    // Members of one clump next to each other.
    std::vector<int> runs(150, 0);
    for (size_t k = 0; k < order.size(); ++k) {
      const int b = p.body[order[k]];
      if (b >= 0 && (k == 0 || p.body[order[k - 1]] != b))
        ++runs[b];
    }
    CHECK(std::count(runs.begin(), runs.end(), 1) == 150);
  }
}
