#include "interlock/solver/checkpoint.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"

#include <cstring>
#include <fstream>
#include <type_traits>

namespace interlock::solver {
namespace {

constexpr std::uint64_t kMagic = 0x4b43504b4c544e49ull; // "INTLKPCK"
constexpr std::uint32_t kVersion = 2; // 2: contact table, wall activity, stages, report

struct Out {
  std::ofstream& f;
  template <class T> void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    f.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T> void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty())
      f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    f.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
};

struct In {
  std::ifstream& f;
  const std::string& path;
  template <class T> void pod(T& v) {
    f.read(reinterpret_cast<char*>(&v), sizeof v);
    if (!f)
      fail(path, "truncated checkpoint");
  }
  template <class T> void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (1ull << 36))
      fail(path, "corrupt checkpoint (vector size)");
    v.resize(n);
    if (n)
      f.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    if (!f)
      fail(path, "truncated checkpoint");
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    s.resize(n);
    f.read(s.data(), static_cast<std::streamsize>(n));
  }
};

std::uint64_t hash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s)
    h = (h ^ c) * 1099511628211ull;
  return h;
}

template <class IO, class P> void particles(IO& io, P& p) {
  io.vec(p.pos);
  io.vec(p.vel);
  io.vec(p.omega);
  io.vec(p.force);
  io.vec(p.torque);
  io.vec(p.fext);
  io.vec(p.rot);
  io.vec(p.inv_mass_c);
  io.vec(p.material);
  io.vec(p.body);
  io.vec(p.id);
  io.vec(p.flags);
  io.vec(p.index_of);
}

template <class IO, class N> void neighbors(IO& io, N& nl) {
  io.vec(nl.start);
  io.vec(nl.j);
  io.vec(nl.fs);
  io.vec(nl.mr);
  io.pod(nl.skin);
  io.pod(nl.builds);
  io.vec(nl.pos0_);
  io.vec(nl.old_id_);
}

template <class IO, class W> void wall(IO& io, W& w) {
  io.str(w.name);
  io.pod(w.point), io.pod(w.normal), io.pod(w.u), io.pod(w.v), io.pod(w.half_u), io.pod(w.half_v);
  io.pod(w.velocity), io.pod(w.material), io.pod(w.servo), io.pod(w.servo_target);
  io.pod(w.servo_area), io.pod(w.servo_gain), io.pod(w.servo_max_speed), io.pod(w.force);
  io.pod(w.active), io.pod(w.point0);
  io.vec(w.cand), io.vec(w.fs), io.vec(w.mr), io.vec(w.cand_id);
}

template <class IO, class R> void progress(IO& io, R& r) {
  io.pod(r.step), io.pod(r.frames), io.pod(r.next_frame), io.pod(r.next_series), io.pod(r.next_checkpoint);
  io.pod(r.stage), io.pod(r.stage_entered), io.pod(r.stage_t0);
  std::uint64_t n = r.series_names.size();
  io.pod(n);
  r.series_names.resize(n);
  for (auto& s : r.series_names)
    io.str(s);
  io.vec(r.series);
  io.vec(r.frame_times);
  n = r.report.size();
  io.pod(n);
  r.report.resize(n);
  for (auto& [k, v] : r.report)
    io.str(k), io.pod(v);
}

template <class IO, class C> void clump(IO& io, C& c) {
  io.pod(c.x), io.pod(c.q), io.pod(c.v), io.pod(c.L), io.pod(c.inertia), io.pod(c.mass);
  io.vec(c.member_body), io.vec(c.member_id);
}

} // namespace

void save_checkpoint(const std::string& path, const Engine& e, const RunProgress& r,
                     const std::string& scene_text) {
  AtomicPath out(path);
  {
    std::ofstream f(out.tmp(), std::ios::binary);
    Out o{f};
    o.pod(kMagic);
    o.pod(kVersion);
    o.pod(hash(scene_text));
    Engine& m = const_cast<Engine&>(e); // the templates take non-const; nothing is changed
    particles(o, m.p);
    neighbors(o, m.nl);
    o.pod(static_cast<std::uint64_t>(e.walls.size()));
    for (auto& w : m.walls)
      wall(o, w);
    o.vec(e.bonds);
    o.pod(static_cast<std::uint64_t>(e.clumps.size()));
    for (auto& c : m.clumps)
      clump(o, c);
    o.pod(e.gravity), o.pod(e.dt), o.pod(e.alpha), o.pod(e.time), o.pod(e.steps), o.pod(e.threads);
    o.pod(e.sort), o.pod(e.bonds_broken);
    o.pod(e.table.n);
    o.vec(e.table.p);
    progress(o, const_cast<RunProgress&>(r));
    if (!f)
      fail(path, "checkpoint write failed");
  }
  out.commit();
}

void load_checkpoint(const std::string& path, Engine& e, RunProgress& r, const std::string& scene_text) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    fail(path, "no checkpoint to resume from");
  In i{f, path};
  std::uint64_t magic = 0, h = 0;
  std::uint32_t ver = 0;
  i.pod(magic);
  if (magic != kMagic)
    fail(path, "not an interlock checkpoint");
  i.pod(ver);
  if (ver != kVersion)
    fail(path, "checkpoint version", std::to_string(ver), "not readable by this build");
  i.pod(h);
  if (h != hash(scene_text))
    fail(path, "checkpoint of a different scene: the scene file changed since the run started");
  particles(i, e.p);
  neighbors(i, e.nl);
  std::uint64_t n = 0;
  i.pod(n);
  e.walls.resize(n);
  for (auto& w : e.walls)
    wall(i, w);
  i.vec(e.bonds);
  i.pod(n);
  e.clumps.resize(n);
  for (auto& c : e.clumps)
    clump(i, c);
  i.pod(e.gravity), i.pod(e.dt), i.pod(e.alpha), i.pod(e.time), i.pod(e.steps), i.pod(e.threads);
  i.pod(e.sort), i.pod(e.bonds_broken);
  i.pod(e.table.n);
  i.vec(e.table.p);
  progress(i, r);
  e.after_load();
}

} // namespace interlock::solver
