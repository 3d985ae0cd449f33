// Sphere-wall contact forces over the walls' candidate lists, in batches like the pair loop
// (pair_forces.cpp): a wall's candidates are tested (Wall::touch, any wall shape), the touching
// ones gathered into arrays with their contact normal and overlap, the contact law runs over the
// arrays (vectorised: the branch-free forms of contact/linear.hpp), and the loads are added to
// the spheres in candidate order. Threads own ranges of sphere indices (below).
#include "interlock/solver/interactions.hpp"

#include "interlock/solver/contact/rolling.hpp"

#include <algorithm>

namespace interlock::solver {
namespace {

constexpr int kBatch = 64;

// A wall's reaction and contact stiffness, summed over the candidates a thread takes.
struct WallPartial {
  V4 force;
  double kn = 0;
};

// One batch of a wall's touching candidates: inputs (v: the sphere's velocity relative to the
// wall), then outputs (force f and torque t on the sphere).
struct WallBatch {
  int n = 0;
  std::int32_t c[kBatch];
  const contact::LinearParams* prm[kBatch];
  alignas(64) double nx[kBatch], ny[kBatch], nz[kBatch], ov[kBatch], r[kBatch];
  alignas(64) double vx[kBatch], vy[kBatch], vz[kBatch], wx[kBatch], wy[kBatch], wz[kBatch];
  alignas(64) double im[kBatch], kn[kBatch], ks[kBatch], gn[kBatch], mu[kBatch];
  alignas(64) double fsx[kBatch], fsy[kBatch], fsz[kBatch];
  alignas(64) double fx[kBatch], fy[kBatch], fz[kBatch], tx[kBatch], ty[kBatch], tz[kBatch],
      fn[kBatch];
};

// The linear contact over the batch (PHYSICS.md "Linear contact"), the wall at rest in its own
// frame: contact point in the middle of the overlap, a = r - ov / 2 from the sphere's centre.
void batch_law(WallBatch& b, double dt) {
  const int n = b.n;
#pragma omp simd
  for (int q = 0; q < n; ++q) {
    const double nx = b.nx[q], ny = b.ny[q], nz = b.nz[q];
    const double a = b.r[q] - 0.5 * b.ov[q];
    // Contact-point velocity relative to the wall: v - a w x n.
    const double cx = b.wy[q] * nz - b.wz[q] * ny, cy = b.wz[q] * nx - b.wx[q] * nz,
                 cz = b.wx[q] * ny - b.wy[q] * nx;
    const double vx = b.vx[q] - a * cx, vy = b.vy[q] - a * cy, vz = b.vz[q] - a * cz;
    const double vn = vx * nx + vy * ny + vz * nz;
    const double im = b.im[q];
    const double meff = (im != 0 ? 1.0 : 0.0) / (im + (im == 0 ? 1.0 : 0.0));
    const double fn = contact::normal_force(b.kn[q], b.gn[q], b.ov[q], vn, meff);
    const double spin = 0.5 * (b.wx[q] * nx + b.wy[q] * ny + b.wz[q] * nz);
    double sx = b.fsx[q], sy = b.fsy[q], sz = b.fsz[q];
    contact::tangential_update(nx, ny, nz, vx - vn * nx, vy - vn * ny, vz - vn * nz, spin * dt,
                               b.ks[q] * dt, b.mu[q] * std::max(fn, 0.0), sx, sy, sz);
    b.fsx[q] = sx, b.fsy[q] = sy, b.fsz[q] = sz;
    b.fx[q] = fn * nx + sx, b.fy[q] = fn * ny + sy, b.fz[q] = fn * nz + sz;
    b.fn[q] = fn;
    // -a n x fs: the shear force's moment about the centre.
    b.tx[q] = -a * (ny * sz - nz * sy), b.ty[q] = -a * (nz * sx - nx * sz),
    b.tz[q] = -a * (nx * sy - ny * sx);
  }
}

// The batch's loads into the spheres and histories into the wall; the reaction and stiffness
// into `sum`, or, with `load`, each candidate's into load[c] (x, y, z: force on the sphere; w:
// stiffness) for the caller to sum in candidate order.
void scatter(Particles& P, Wall& w, WallBatch& b, double dt, WallPartial& sum, V4* load) {
  for (int q = 0; q < b.n; ++q) {
    const int c = b.c[q], i = w.cand[c];
    w.fs[c] = V4{b.fsx[q], b.fsy[q], b.fsz[q], 1};
    const V4 f{b.fx[q], b.fy[q], b.fz[q], 0};
    add(P.force[i], f);
    add(P.torque[i], V4{b.tx[q], b.ty[q], b.tz[q], 0});
    if (b.prm[q]->rolling == 1) {
      const V4 n{b.nx[q], b.ny[q], b.nz[q], 0};
      contact::rolling_moment(b.prm[q]->mu_r, b.kn[q], b.r[q], n, dt * P.omega[i], b.fn[q],
                              w.mr[c]);
      add(P.torque[i], w.mr[c]);
    }
    if (load) {
      load[c] = V4{f.x, f.y, f.z, b.kn[q]};
      continue;
    }
    sum.kn += b.kn[q];
    sub(sum.force, f);
  }
  b.n = 0;
}

// Candidates [c0, c1) of wall w: the touching ones through the batch; the others lose their
// history (and load nothing). `Plane`: w is an infinite plane (its test inline).
template <bool Plane>
void wall_range_of(Particles& P, Wall& w, long c0, long c1, const ContactTable& t, double dt,
                   WallBatch& b, WallPartial& sum, V4* load) {
  for (long c = c0; c < c1; ++c) {
    const int i = w.cand[c];
    const V4& x = P.pos[i];
    V4 n;
    double ov;
    if (!(Plane ? w.touch_plane(x, n, ov) : w.touch(x, n, ov))) {
      w.fs[c] = V4{};
      w.mr[c] = V4{};
      if (load)
        load[c] = V4{};
      continue;
    }
    const int q = b.n++;
    const auto& prm = t.get(w.material, P.material[i]);
    const auto k = contact::stiffness(prm, x.w, x.w);
    const V4 v = P.vel[i] - w.velocity;
    const V4& om = P.omega[i];
    const V4& h = w.fs[c];
    b.c[q] = static_cast<std::int32_t>(c);
    b.prm[q] = &prm;
    b.nx[q] = n.x, b.ny[q] = n.y, b.nz[q] = n.z, b.ov[q] = ov, b.r[q] = x.w;
    b.vx[q] = v.x, b.vy[q] = v.y, b.vz[q] = v.z, b.wx[q] = om.x, b.wy[q] = om.y, b.wz[q] = om.z;
    b.im[q] = P.inv_mass_c[i], b.kn[q] = k.kn, b.ks[q] = k.ks, b.gn[q] = prm.gamma_n,
    b.mu[q] = prm.mu;
    b.fsx[q] = h.x, b.fsy[q] = h.y, b.fsz[q] = h.z;
    if (b.n == kBatch) {
      batch_law(b, dt);
      scatter(P, w, b, dt, sum, load);
    }
  }
  if (b.n > 0) {
    batch_law(b, dt);
    scatter(P, w, b, dt, sum, load);
  }
}

void wall_range(Particles& P, Wall& w, long c0, long c1, const ContactTable& t, double dt, WallBatch& b,
                WallPartial& sum, V4* load) {
  if (w.finite())
    wall_range_of<false>(P, w, c0, c1, t, dt, b, sum, load);
  else
    wall_range_of<true>(P, w, c0, c1, t, dt, b, sum, load);
}

// The candidates of wall w among spheres [lo, hi): [c0, c1) (the candidates are in sphere order).
void candidates_in(const Wall& w, int lo, int hi, long& c0, long& c1) {
  c0 = std::lower_bound(w.cand.begin(), w.cand.end(), lo) - w.cand.begin();
  c1 = std::lower_bound(w.cand.begin() + c0, w.cand.end(), hi) - w.cand.begin();
}

// Each thread's batch scratch, kept between steps.
WallBatch& thread_batch() {
  static thread_local WallBatch batch;
  return batch;
}

} // namespace

void wall_forces(Particles& P, std::vector<Wall>& walls, const ContactTable& t, double dt,
                 const ThreadRanges& r, ThreadBuffers& tb) {
  long total = 0;
  for (const auto& w : walls)
    total += static_cast<long>(w.cand.size());
  const int n = static_cast<int>(P.size());
  if (r.threads() <= 1 || r.size() != n || total <= 1024) {
    for (auto& w : walls) {
      WallPartial sum;
      wall_range(P, w, 0, static_cast<long>(w.cand.size()), t, dt, thread_batch(), sum, nullptr);
      add(w.force, sum.force);
      w.kn_sum += sum.kn;
    }
    return;
  }
  // Thread q takes, on every wall, the candidates in its sphere range (the step's ranges: a
  // sphere's state stays with one thread; a wall's candidates are in index order), so a sphere
  // in a corner, touching two walls, is loaded by one thread and the walls need no barrier
  // between them. The candidates' loads are kept and each wall's reaction is summed after, in
  // candidate order: the same sums as one thread's, whatever the ranges.
  wall_loads_open(walls, tb);
  on_ranges(r, n, [&](int, int lo, int hi) { wall_loads(P, walls, t, dt, lo, hi, tb); });
  tb.wall_sum.resize(walls.size()); // the one-thread sums, in candidate order
  wall_loads_carry(walls, tb, 0, n, nullptr, tb.wall_sum.data());
  wall_loads_apply(walls, tb.wall_sum.data());
}

void wall_loads_open(const std::vector<Wall>& walls, ThreadBuffers& tb) {
  tb.wall_load.resize(walls.size());
  for (size_t wi = 0; wi < walls.size(); ++wi)
    tb.wall_load[wi].resize(walls[wi].cand.size());
}

void wall_loads(Particles& P, std::vector<Wall>& walls, const ContactTable& t, double dt, int lo, int hi,
                ThreadBuffers& tb) {
  WallBatch& b = thread_batch();
  for (size_t wi = 0; wi < walls.size(); ++wi) {
    Wall& w = walls[wi];
    long c0, c1;
    candidates_in(w, lo, hi, c0, c1);
    WallPartial unused;
    wall_range(P, w, c0, c1, t, dt, b, unused, tb.wall_load[wi].data());
  }
}

void wall_loads_carry(const std::vector<Wall>& walls, const ThreadBuffers& tb, int lo, int hi, const V4* from,
                      V4* to) {
  for (size_t wi = 0; wi < walls.size(); ++wi) {
    const Wall& w = walls[wi];
    long c0, c1;
    candidates_in(w, lo, hi, c0, c1);
    WallPartial sum;
    if (from)
      sum = {V4{from[wi].x, from[wi].y, from[wi].z, 0}, from[wi].w};
    for (long c = c0; c < c1; ++c) { // a candidate apart adds zeros: the sums are exact
      const V4& l = tb.wall_load[wi][c];
      sum.kn += l.w;
      sub(sum.force, V4{l.x, l.y, l.z, 0});
    }
    to[wi] = V4{sum.force.x, sum.force.y, sum.force.z, sum.kn};
  }
}

void wall_loads_apply(std::vector<Wall>& walls, const V4* sums) {
  for (size_t wi = 0; wi < walls.size(); ++wi) {
    add(walls[wi].force, V4{sums[wi].x, sums[wi].y, sums[wi].z, 0});
    walls[wi].kn_sum += sums[wi].w;
  }
}

} // namespace interlock::solver
