#include "interlock/clumpgen/spheres.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <queue>
#include <memory>
#include <random>

namespace interlock::clumpgen {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

struct SurfacePoint {
  Vec3 p, n;
};

// Area-weighted random points on the surface with their face's outward normal.
class SurfaceSampler {
public:
  SurfaceSampler(const Mesh& m, std::uint64_t seed) : m_(m), rng_(seed) {
    double acc = 0;
    for (const auto& t : m.f) {
      const Vec3 u = sub(m.v[t[1]], m.v[t[0]]), w = sub(m.v[t[2]], m.v[t[0]]);
      const Vec3 c{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double a = norm(c);
      acc += a;
      cdf_.push_back(acc);
      normal_.push_back(a > 0 ? Vec3{c[0] / a, c[1] / a, c[2] / a} : Vec3{0, 0, 1});
    }
  }
  SurfacePoint next() {
    const double x = std::uniform_real_distribution<double>(0, cdf_.back())(rng_);
    const size_t f = std::min(cdf_.size() - 1,
                              static_cast<size_t>(std::lower_bound(cdf_.begin(), cdf_.end(), x) - cdf_.begin()));
    double a = std::uniform_real_distribution<double>(0, 1)(rng_);
    double b = std::uniform_real_distribution<double>(0, 1)(rng_);
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    const auto& t = m_.f[f];
    const auto &A = m_.v[t[0]], &B = m_.v[t[1]], &C = m_.v[t[2]];
    Vec3 p;
    for (int k = 0; k < 3; ++k)
      p[k] = A[k] + a * (B[k] - A[k]) + b * (C[k] - A[k]);
    return {p, normal_[f]};
  }

private:
  const Mesh& m_;
  std::mt19937_64 rng_;
  std::vector<double> cdf_;
  std::vector<Vec3> normal_;
};

// Interior sample points on a regular grid (rows along x from the mesh's exact inside
// intervals), bucketed in a dense cell grid (points sorted by cell, CSR offsets) for "points
// within a sphere" queries.
class InteriorPoints {
public:
  // `shift` (fractions of a cell) moves the grid: each round of make_clump draws a fresh set so
  // that the spheres chosen against one set are judged on another.
  InteriorPoints(const MeshQuery& q, double volume, int target, const Vec3& shift) {
    h_ = std::cbrt(volume / target);
    lo_ = q.lo();
    const Vec3 hi = q.hi();
    std::vector<Vec3> pts;
    for (double y = lo_[1] + (shift[1] + 1e-7) * h_; y < hi[1]; y += h_)
      for (double z = lo_[2] + (shift[2] + 2e-7) * h_; z < hi[2]; z += h_)
        for (const auto& [a, b] : q.inside_along_x(y, z))
          for (double x = lo_[0] + (std::floor((a - lo_[0]) / h_) + shift[0]) * h_; x < b; x += h_)
            if (x > a)
              pts.push_back({x, y, z});
    cell_ = 2 * h_;
    for (int k = 0; k < 3; ++k)
      n_[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo_[k]) / cell_)) + 1);
    std::vector<int> cell_of(pts.size());
    start_.assign(static_cast<size_t>(n_[0]) * n_[1] * n_[2] + 1, 0);
    for (size_t i = 0; i < pts.size(); ++i) {
      cell_of[i] = index(clamp_coord(pts[i]));
      ++start_[cell_of[i] + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c)
      start_[c] += start_[c - 1];
    pts_.resize(pts.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < pts.size(); ++i)
      pts_[fill[cell_of[i]]++] = pts[i];
  }
  size_t size() const { return pts_.size(); }
  template <class F> void within(const Sphere& s, F&& f) const {
    const auto c0 = clamp_coord({s[0] - s[3], s[1] - s[3], s[2] - s[3]});
    const auto c1 = clamp_coord({s[0] + s[3], s[1] + s[3], s[2] + s[3]});
    const double r2 = s[3] * s[3];
    for (int a = c0[0]; a <= c1[0]; ++a)
      for (int b = c0[1]; b <= c1[1]; ++b)
        for (int c = c0[2]; c <= c1[2]; ++c) {
          const int cell = (a * n_[1] + b) * n_[2] + c;
          for (int i = start_[cell]; i < start_[cell + 1]; ++i) {
            const auto& p = pts_[i];
            const double dx = p[0] - s[0], dy = p[1] - s[1], dz = p[2] - s[2];
            if (dx * dx + dy * dy + dz * dz <= r2)
              f(i);
          }
        }
  }

private:
  std::array<int, 3> clamp_coord(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo_[k]) / cell_)), 0, n_[k] - 1);
    return c;
  }
  int index(const std::array<int, 3>& c) const { return (c[0] * n_[1] + c[1]) * n_[2] + c[2]; }
  double h_ = 0, cell_ = 0;
  Vec3 lo_{};
  std::array<int, 3> n_{};
  std::vector<Vec3> pts_;
  std::vector<int> start_;
};

// Coverage bookkeeping over the interior points.
struct Coverage {
  const InteriorPoints& pts;
  std::vector<int> count;
  size_t covered = 0;
  explicit Coverage(const InteriorPoints& p) : pts(p), count(p.size(), 0) {}
  int gain(const Sphere& s) const {
    int g = 0;
    pts.within(s, [&](int i) { g += count[i] == 0; });
    return g;
  }
  int unique(const Sphere& s) const {
    int g = 0;
    pts.within(s, [&](int i) { g += count[i] == 1; });
    return g;
  }
  void add(const Sphere& s) {
    pts.within(s, [&](int i) { covered += count[i]++ == 0; });
  }
  void remove(const Sphere& s) {
    pts.within(s, [&](int i) { covered -= --count[i] == 0; });
  }
  double uncovered() const { return 1.0 - static_cast<double>(covered) / pts.size(); }
};

double equivalent_radius(double volume) { return std::cbrt(3 * volume / (4 * kPi)); }

std::vector<Sphere> greedy_select(const std::vector<Sphere>& cand, Coverage& cov,
                                  std::vector<Sphere> chosen, double goal, int max_spheres) {
  using Item = std::pair<int, int>; // gain, -index (ties: lower index first)
  std::priority_queue<Item> heap;
  for (int i = 0; i < static_cast<int>(cand.size()); ++i)
    heap.push({cov.gain(cand[i]), -i});
  while (cov.uncovered() > goal && static_cast<int>(chosen.size()) < max_spheres && !heap.empty()) {
    const auto [g, ni] = heap.top();
    heap.pop();
    const int i = -ni;
    const int fresh = cov.gain(cand[i]);
    if (fresh <= 0)
      continue;
    if (!heap.empty() && fresh < heap.top().first) {
      heap.push({fresh, ni});
      continue;
    }
    chosen.push_back(cand[i]);
    cov.add(cand[i]);
  }
  return chosen;
}

// One pass over the spheres in ascending order of the volume only they cover: each is dropped
// if the clump still meets the goal without it (its unique share is recounted when its turn
// comes, since earlier removals change it).
void prune(std::vector<Sphere>& chosen, Coverage& cov, double goal) {
  std::vector<std::pair<int, int>> order; // unique count, index
  for (int k = 0; k < static_cast<int>(chosen.size()); ++k)
    order.push_back({cov.unique(chosen[k]), k});
  std::sort(order.begin(), order.end());
  std::vector<char> drop(chosen.size(), 0);
  size_t left = chosen.size();
  for (const auto& [u0, k] : order) {
    if (left == 1)
      break;
    const int u = cov.unique(chosen[k]);
    if (cov.uncovered() + static_cast<double>(u) / cov.pts.size() <= goal) {
      cov.remove(chosen[k]);
      drop[k] = 1;
      --left;
    }
  }
  std::vector<Sphere> kept;
  for (size_t k = 0; k < chosen.size(); ++k)
    if (!drop[k])
      kept.push_back(chosen[k]);
  chosen = std::move(kept);
}

} // namespace

Sphere shrinking_ball(const MeshQuery& q, const Vec3& p, const Vec3& n, double r0) {
  const Vec3 m{-n[0], -n[1], -n[2]};
  double r = r0;
  for (int it = 0; it < 60; ++it) {
    const Vec3 c{p[0] + r * m[0], p[1] + r * m[1], p[2] + r * m[2]};
    const Vec3 qp = q.closest(c);
    const double d = norm(sub(c, qp));
    if (d >= r * (1 - 1e-6))
      break;
    const Vec3 w = sub(qp, p);
    const double den = 2 * dot(w, m);
    double rn = den > 1e-300 ? dot(w, w) / den : 0.5 * r;
    if (!(rn < r))
      rn = 0.5 * r;
    const bool done = r - rn < 1e-9 * r0;
    r = rn;
    if (done)
      break;
  }
  return {p[0] + r * m[0], p[1] + r * m[1], p[2] + r * m[2], r};
}

Sphere refine_ball(const MeshQuery& q, const Sphere& s) {
  // Steps shorter than the current distance stay inside the current ball, hence inside the
  // solid: no inside test is needed. One closest-point query per step.
  Vec3 c{s[0], s[1], s[2]};
  Vec3 qp = q.closest(c);
  double d = norm(sub(c, qp));
  double step = 0.25 * d;
  for (int it = 0; it < 25 && step > 5e-3 * d; ++it) {
    const Vec3 g = sub(c, qp);
    const double gl = norm(g);
    if (gl <= 0)
      break;
    const Vec3 cn{c[0] + step * g[0] / gl, c[1] + step * g[1] / gl, c[2] + step * g[2] / gl};
    const Vec3 qn = q.closest(cn);
    const double dn = norm(sub(cn, qn));
    if (dn > d) {
      c = cn;
      qp = qn;
      d = dn;
      step = std::min(1.2 * step, 0.9 * d);
    } else {
      step *= 0.5;
    }
  }
  return d > s[3] ? Sphere{c[0], c[1], c[2], d} : s;
}

ClumpResult make_clump(const Mesh& m, const MeshQuery& q, double vs, const ClumpOptions& o,
                       const std::string& source) {
  const double req = equivalent_radius(vs);
  const double rmin = o.min_radius > 0 ? o.min_radius : 0.01 * req;
  // No inscribed sphere is wider than the bounding box's smallest extent.
  const Vec3 ext = sub(q.hi(), q.lo());
  const double r0 = 0.5 * std::min({ext[0], ext[1], ext[2]});
  // Finer sampling for smaller targets (the uncovered volume sits in ever thinner slivers).
  const int npts = static_cast<int>(std::min(400000.0, std::max(1.0, 0.087 / o.ev_target) * o.interior_points));
  auto shift_of = [](int round) { // van der Corput-like offsets in (0, 1)
    return Vec3{std::fmod(0.5 + 0.618034 * round, 1.0), std::fmod(0.5 + 0.414214 * round, 1.0),
                std::fmod(0.5 + 0.732051 * round, 1.0)};
  };
  auto pts = std::make_unique<InteriorPoints>(q, vs, npts, shift_of(0));
  if (pts->size() < 100)
    fail(source, "mesh too thin to sample its interior");
  auto cov = std::make_unique<Coverage>(*pts);
  auto resample = [&](int round, const std::vector<Sphere>& chosen) {
    cov.reset();
    pts = std::make_unique<InteriorPoints>(q, vs, npts, shift_of(round));
    cov = std::make_unique<Coverage>(*pts);
    for (const auto& s : chosen)
      cov->add(s);
  };
  SurfaceSampler surf(m, o.seed);
  ClumpResult res;
  double goal = o.ev_target * 0.97; // the point estimate aims a little below the target
  std::vector<Sphere> cand;
  // A batch of candidates: shrinking balls at surface samples, and (a third of them) refined
  // uphill; refined balls gather at few maxima, so near-copies (centres and radii within 5 %
  // of the radius) are kept once, largest first.
  auto add_candidates = [&](int n) {
    std::vector<Sphere> refined;
    for (int k = 0; k < n; ++k) {
      const auto sp = surf.next();
      const Sphere s = shrinking_ball(q, sp.p, sp.n, r0);
      if (s[3] < rmin)
        continue;
      cand.push_back(s);
      if (k % 3 == 0)
        refined.push_back(refine_ball(q, s));
    }
    std::sort(refined.begin(), refined.end(), [](const Sphere& a, const Sphere& b) { return a[3] > b[3]; });
    std::vector<Sphere> kept;
    for (const auto& r : refined) {
      bool copy = false;
      for (const auto& k : kept)
        copy = copy || (std::abs(k[3] - r[3]) < 0.05 * k[3] &&
                        norm(sub({k[0], k[1], k[2]}, {r[0], r[1], r[2]})) < 0.05 * k[3]);
      if (!copy)
        kept.push_back(r);
    }
    cand.insert(cand.end(), kept.begin(), kept.end());
  };
  if (o.method == "greedy")
    add_candidates(o.candidates);
  double fm_tol = o.fm_tolerance;
  for (int round = 0; round < 8; ++round) {
    if (round > 0)
      resample(round, res.spheres);
    if (o.method == "greedy") {
      res.spheres = greedy_select(cand, *cov, res.spheres, goal, o.max_spheres);
      // The candidates ran out before the goal (corners): draw another batch and go on.
      for (int more = 0; more < 6 && cov->uncovered() > goal &&
                         static_cast<int>(res.spheres.size()) < o.max_spheres;
           ++more) {
        add_candidates(o.candidates);
        res.spheres = greedy_select(cand, *cov, res.spheres, goal, o.max_spheres);
      }
      prune(res.spheres, *cov, goal);
    } else {
      for (int tries = 0; tries < 200000 && cov->uncovered() > goal &&
                          static_cast<int>(res.spheres.size()) < o.max_spheres;
           ++tries) {
        const auto sp = surf.next();
        bool inside = false;
        for (const auto& s : res.spheres)
          inside = inside || norm(sub(sp.p, {s[0], s[1], s[2]})) <= s[3] * (1 + fm_tol);
        if (inside)
          continue;
        const Sphere s = shrinking_ball(q, sp.p, sp.n, r0);
        if (s[3] < rmin)
          continue;
        res.spheres.push_back(s);
        cov->add(s);
      }
      // Every remaining surface point lies near a sphere: the tolerance now blocks progress.
      if (cov->uncovered() > goal)
        fm_tol = 0;
    }
    res.fidelity = measure_fidelity(q, vs, res.spheres);
    if (res.fidelity.ev <= o.ev_target)
      break;
    if (static_cast<int>(res.spheres.size()) >= o.max_spheres)
      fail(source, "--max-spheres", std::to_string(o.max_spheres),
           fmt::format("E_V target {:g} not reached: {:.4f} with {} spheres", o.ev_target,
                       res.fidelity.ev, res.spheres.size()));
    goal *= std::min(0.98, o.ev_target / res.fidelity.ev);
  }
  if (res.fidelity.ev > o.ev_target)
    fail(source, "--ev", fmt::format("{:g}", o.ev_target),
         fmt::format("not reached: {:.4f} with {} spheres (raise --max-spheres or lower "
                     "--min-radius)",
                     res.fidelity.ev, res.spheres.size()));
  if (res.fidelity.symdiff > o.symdiff_factor * o.ev_target * vs)
    fail(source, "symmetric difference", fmt::format("{:.4f} V_S", res.fidelity.symdiff / vs),
         fmt::format("exceeds {:g} x the E_V target: the clump protrudes", o.symdiff_factor));
  return res;
}

} // namespace interlock::clumpgen
