#include "interlock/solver/bodies/clump.hpp"

#include "interlock/solver/quaternion.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

namespace interlock::solver {
namespace {

double damp(double f, double v, double a) {
  return f - a * std::abs(f) * (v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0);
}

// Member i at the world-frame offset r from its body (centroid x, velocity v, angular velocity w).
void place_member(Particles& p, int i, const V4& x, const V4& v, const V4& w, const V4& r) {
  p.pos[i] = {x.x + r.x, x.y + r.y, x.z + r.z, p.pos[i].w};
  const double iv = p.vel[i].w, iw = p.omega[i].w;
  p.vel[i] = v + cross(w, r);
  p.vel[i].w = iv;
  p.omega[i] = {w.x, w.y, w.z, iw};
}

// The members from the body state, with the body's angular velocity w.
void place(Particles& p, const Clump& c, const V4& w) {
  for (size_t m = 0; m < c.member_id.size(); ++m)
    place_member(p, p.index_of[c.member_id[m]], c.x, c.v, w, rotate(c.q, c.member_body[m]));
}

} // namespace

V4 Clump::to_world(const V4& b) const { return rotate(q, b); }

V4 Clump::omega() const {
  const V4 pi = rotate_inv(q, L);
  return rotate(q, {pi.x / inertia.x, pi.y / inertia.y, pi.z / inertia.z, 0});
}

double Clump::kinetic_energy() const {
  const V4 pi = rotate_inv(q, L);
  return 0.5 * mass * dot(v, v) +
         0.5 * (pi.x * pi.x / inertia.x + pi.y * pi.y / inertia.y + pi.z * pi.z / inertia.z);
}

void place_members(Particles& p, const Clump& c) { place(p, c, c.omega()); }

int add_clump(Particles& p, std::vector<Clump>& clumps, const ClumpTemplate& t, double density,
              const V4& x, const std::array<double, 4>& q, int material) {
  Clump c;
  c.x = x;
  c.q = q;
  c.mass = density * t.volume;
  c.inertia = {density * t.principal_moments[0], density * t.principal_moments[1],
               density * t.principal_moments[2], 0};
  const int index = static_cast<int>(clumps.size());
  for (const auto& s : t.spheres) {
    c.member_body.push_back({s[0], s[1], s[2], s[3]});
    c.member_id.push_back(static_cast<std::int32_t>(p.size()));
    // Contact mass is the clump's; the member itself is moved by the body.
    p.add({0, 0, 0, 0}, s[3], c.mass, material, index);
  }
  clumps.push_back(c);
  place_members(p, clumps.back());
  return index;
}

std::vector<std::int32_t> clump_memory_order(const Particles& p, const std::vector<Clump>& clumps) {
  std::vector<std::pair<std::int32_t, std::int32_t>> first(clumps.size());
  for (size_t c = 0; c < clumps.size(); ++c)
    first[c] = {clumps[c].member_id.empty() ? -1 : p.index_of[clumps[c].member_id[0]], static_cast<std::int32_t>(c)};
  std::sort(first.begin(), first.end());
  std::vector<std::int32_t> order(clumps.size());
  for (size_t k = 0; k < first.size(); ++k)
    order[k] = first[k].second;
  return order;
}

ClumpMembers clump_members(const Particles& p, const std::vector<Clump>& clumps, std::vector<std::int32_t> order) {
  ClumpMembers m;
  size_t total = 0;
  for (const std::int32_t c : order)
    total += clumps[c].member_id.size();
  m.start.reserve(order.size() + 1);
  m.index.reserve(total);
  m.shape.reserve(order.size());
  m.start.push_back(0);
  // Shapes by their exact offsets (the bits: a shape is shared only where it is the same).
  std::map<std::string, std::int32_t> seen;
  for (const std::int32_t c : order) {
    const Clump& k = clumps[c];
    for (size_t j = 0; j < k.member_id.size(); ++j)
      m.index.push_back(p.index_of[k.member_id[j]]);
    m.start.push_back(static_cast<std::int32_t>(m.index.size()));
    std::string key(reinterpret_cast<const char*>(k.member_body.data()), k.member_body.size() * sizeof(V4));
    const auto [at, fresh] = seen.emplace(std::move(key), static_cast<std::int32_t>(m.body.size()));
    if (fresh)
      m.body.insert(m.body.end(), k.member_body.begin(), k.member_body.end());
    m.shape.push_back(at->second);
  }
  m.order = std::move(order);
  return m;
}

namespace {

constexpr int kLanes = 64; // clumps a block

// A block of clumps' body state as arrays, one lane a clump: the integration's arithmetic runs
// over the lanes as vector loops, each lane doing the one-body operations in their order (no
// fused multiply-adds), so the numbers are those of one clump at a time.
struct ClumpLanes {
  int n = 0;
  alignas(64) double m[kLanes], ix[kLanes], iy[kLanes], iz[kLanes];
  alignas(64) double x[kLanes], y[kLanes], z[kLanes], vx[kLanes], vy[kLanes], vz[kLanes];
  alignas(64) double lx[kLanes], ly[kLanes], lz[kLanes], q0[kLanes], q1[kLanes], q2[kLanes], q3[kLanes];
  alignas(64) double fx[kLanes], fy[kLanes], fz[kLanes], tx[kLanes], ty[kLanes], tz[kLanes];
  alignas(64) double px[kLanes], py[kLanes], pz[kLanes], wx[kLanes], wy[kLanes], wz[kLanes];
  alignas(64) double th[kLanes], sh[kLanes], ch[kLanes];
};

// The members of a block as arrays: body-frame centre, their clump's lane, and the placed state.
struct MemberLanes {
  std::vector<int> lane, index;
  std::vector<double> bx, by, bz, rx, ry, rz;
  void resize(size_t n) {
    for (auto* v : {&lane, &index})
      v->resize(n);
    for (auto* v : {&bx, &by, &bz, &rx, &ry, &rz})
      v->resize(n);
  }
};

// Free rotation about body axis K for time h (the clump header's splitting): the body turns by
// theta = h pi_K / I_K, the body-frame momentum pi by -theta about the same axis. One sine and
// cosine of the half angle give the quaternion and the full angle's; they are the library's,
// lane by lane.
template <int K>
void axis_flow(ClumpLanes& b, double h) {
  const int n = b.n;
  const double* pk = K == 0 ? b.px : K == 1 ? b.py : b.pz;
  const double* ik = K == 0 ? b.ix : K == 1 ? b.iy : b.iz;
#pragma omp simd
  for (int q = 0; q < n; ++q)
    b.th[q] = h * pk[q] / ik[q];
  for (int q = 0; q < n; ++q) {
    b.sh[q] = std::sin(b.th[q] / 2);
    b.ch[q] = std::cos(b.th[q] / 2);
  }
#pragma omp simd
  for (int q = 0; q < n; ++q) {
    const double sh = b.sh[q], ch = b.ch[q];
    const double c = 1 - 2 * sh * sh, s = 2 * sh * ch;
    const double x = b.px[q], y = b.py[q], z = b.pz[q];
    if constexpr (K == 0) {
      b.py[q] = c * y + s * z;
      b.pz[q] = -s * y + c * z;
    } else if constexpr (K == 1) {
      b.px[q] = c * x - s * z;
      b.pz[q] = s * x + c * z;
    } else {
      b.px[q] = c * x + s * y;
      b.py[q] = -s * x + c * y;
    }
    multiply_components(b.q0[q], b.q1[q], b.q2[q], b.q3[q], ch, K == 0 ? sh : 0.0, K == 1 ? sh : 0.0,
                        K == 2 ? sh : 0.0, b.q0[q], b.q1[q], b.q2[q], b.q3[q]);
  }
}

// One block: the bodies' loads from their members, the bodies integrated, the members placed.
// The clumps order[k0 .. k0 + n) of `cm`.
void integrate_block(Particles& p, std::vector<Clump>& clumps, const ClumpMembers& cm, long k0, int n, const V4& g,
                     double dt, double alpha, ClumpLanes& b, MemberLanes& ml) {
  b.n = n;
  const std::int32_t* ids = cm.order.data() + k0;
  const std::int32_t* start = cm.start.data() + k0;
  for (int q = 0; q < n; ++q) {
    // The clumps come in their members' memory order, not their own: fetch the records a few
    // ahead.
    if (q + 4 < n) {
      const char* a = reinterpret_cast<const char*>(&clumps[ids[q + 4]]);
      for (size_t o = 0; o < sizeof(Clump); o += 64)
        __builtin_prefetch(a + o);
    }
    const Clump& c = clumps[ids[q]];
    b.m[q] = c.mass, b.ix[q] = c.inertia.x, b.iy[q] = c.inertia.y, b.iz[q] = c.inertia.z;
    b.x[q] = c.x.x, b.y[q] = c.x.y, b.z[q] = c.x.z, b.vx[q] = c.v.x, b.vy[q] = c.v.y, b.vz[q] = c.v.z;
    b.lx[q] = c.L.x, b.ly[q] = c.L.y, b.lz[q] = c.L.z;
    b.q0[q] = c.q[0], b.q1[q] = c.q[1], b.q2[q] = c.q[2], b.q3[q] = c.q[3];
    // Forces on the members sum to the body; torques about its centroid.
    V4 F{c.mass * g.x, c.mass * g.y, c.mass * g.z, 0}, T{};
    for (std::int32_t k = start[q]; k < start[q + 1]; ++k) {
      const int i = cm.index[k];
      const V4 f = p.force[i] + p.fext[i];
      add(F, f);
      add(T, cross(p.pos[i] - c.x, f));
      add(T, p.torque[i]);
    }
    b.fx[q] = F.x, b.fy[q] = F.y, b.fz[q] = F.z, b.tx[q] = T.x, b.ty[q] = T.y, b.tz[q] = T.z;
  }
  const size_t members = static_cast<size_t>(start[n] - start[0]);
  if (alpha > 0) { // local damping against the body's velocity and angular velocity
#pragma omp simd
    for (int q = 0; q < n; ++q) {
      double ax, ay, az, wx, wy, wz;
      rotate_components(b.q0[q], -b.q1[q], -b.q2[q], -b.q3[q], b.lx[q], b.ly[q], b.lz[q], ax, ay, az);
      rotate_components(b.q0[q], b.q1[q], b.q2[q], b.q3[q], ax / b.ix[q], ay / b.iy[q], az / b.iz[q], wx, wy, wz);
      b.fx[q] = damp(b.fx[q], b.vx[q], alpha), b.fy[q] = damp(b.fy[q], b.vy[q], alpha),
      b.fz[q] = damp(b.fz[q], b.vz[q], alpha);
      b.tx[q] = damp(b.tx[q], wx, alpha), b.ty[q] = damp(b.ty[q], wy, alpha), b.tz[q] = damp(b.tz[q], wz, alpha);
    }
  }
#pragma omp simd
  for (int q = 0; q < n; ++q) {
    const double s = dt / b.m[q];
    b.vx[q] = b.vx[q] + s * b.fx[q], b.vy[q] = b.vy[q] + s * b.fy[q], b.vz[q] = b.vz[q] + s * b.fz[q];
    b.x[q] = b.x[q] + dt * b.vx[q], b.y[q] = b.y[q] + dt * b.vy[q], b.z[q] = b.z[q] + dt * b.vz[q];
    b.lx[q] = b.lx[q] + dt * b.tx[q], b.ly[q] = b.ly[q] + dt * b.ty[q], b.lz[q] = b.lz[q] + dt * b.tz[q];
    rotate_components(b.q0[q], -b.q1[q], -b.q2[q], -b.q3[q], b.lx[q], b.ly[q], b.lz[q], b.px[q], b.py[q], b.pz[q]);
  }
  axis_flow<0>(b, dt / 2);
  axis_flow<1>(b, dt / 2);
  axis_flow<2>(b, dt);
  axis_flow<1>(b, dt / 2);
  axis_flow<0>(b, dt / 2);
#pragma omp simd
  for (int q = 0; q < n; ++q) {
    const double r = std::sqrt(b.q0[q] * b.q0[q] + b.q1[q] * b.q1[q] + b.q2[q] * b.q2[q] + b.q3[q] * b.q3[q]);
    b.q0[q] /= r, b.q1[q] /= r, b.q2[q] /= r, b.q3[q] /= r;
    rotate_components(b.q0[q], b.q1[q], b.q2[q], b.q3[q], b.px[q], b.py[q], b.pz[q], b.lx[q], b.ly[q], b.lz[q]);
    rotate_components(b.q0[q], b.q1[q], b.q2[q], b.q3[q], b.px[q] / b.ix[q], b.py[q] / b.iy[q], b.pz[q] / b.iz[q],
                      b.wx[q], b.wy[q], b.wz[q]);
  }
  // The members: their offsets rotated over all the block's members at once.
  ml.resize(members);
  size_t k = 0;
  for (int q = 0; q < n; ++q) {
    Clump& c = clumps[ids[q]];
    c.x = {b.x[q], b.y[q], b.z[q], c.x.w};
    c.v = {b.vx[q], b.vy[q], b.vz[q], c.v.w};
    c.L = {b.lx[q], b.ly[q], b.lz[q], c.L.w};
    c.q = {b.q0[q], b.q1[q], b.q2[q], b.q3[q]};
    const std::int32_t shift = cm.shape[k0 + q] - start[q]; // member e's centre: body[e + shift]
    for (std::int32_t e = start[q]; e < start[q + 1]; ++e, ++k) {
      const V4& o = cm.body[e + shift];
      ml.lane[k] = q;
      ml.index[k] = cm.index[e];
      ml.bx[k] = o.x, ml.by[k] = o.y, ml.bz[k] = o.z;
    }
  }
  const int nm = static_cast<int>(members);
  const int* lane = ml.lane.data();
#pragma omp simd
  for (int k = 0; k < nm; ++k) {
    const int q = lane[k];
    rotate_components(b.q0[q], b.q1[q], b.q2[q], b.q3[q], ml.bx[k], ml.by[k], ml.bz[k], ml.rx[k], ml.ry[k], ml.rz[k]);
  }
  for (int k = 0; k < nm; ++k) {
    const int q = lane[k], i = ml.index[k];
    const V4 w{b.wx[q], b.wy[q], b.wz[q], 0};
    place_member(p, i, {b.x[q], b.y[q], b.z[q], 0}, {b.vx[q], b.vy[q], b.vz[q], 0}, w,
                 {ml.rx[k], ml.ry[k], ml.rz[k], 0});
    V4& a = p.rot[i];
    a.x += dt * w.x, a.y += dt * w.y, a.z += dt * w.z;
  }
}

} // namespace

void integrate_clumps(Particles& p, std::vector<Clump>& clumps, const ClumpMembers& cm, const V4& g, double dt,
                      double alpha, int threads) {
  // Each clump reads its members' forces and writes only its own members: independent, so the
  // blocks may run on any thread.
  const long nc = static_cast<long>(cm.order.size());
  const long blocks = (nc + kLanes - 1) / kLanes;
#pragma omp parallel num_threads(threads) if (threads > 1 && blocks > 1)
  {
    static thread_local ClumpLanes lanes;
    static thread_local MemberLanes members;
#pragma omp for schedule(static)
    for (long k = 0; k < blocks; ++k) {
      const long lo = k * kLanes;
      integrate_block(p, clumps, cm, lo, static_cast<int>(std::min<long>(kLanes, nc - lo)), g, dt, alpha, lanes,
                      members);
    }
  }
}

} // namespace interlock::solver
