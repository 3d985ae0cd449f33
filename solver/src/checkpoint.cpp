#include "interlock/solver/checkpoint.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/hash.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

namespace interlock::solver {
namespace {

constexpr std::uint64_t kMagic = 0x4b43504b4c544e49ull; // "INTLKPCK"
// 2: contact table, wall activity, stages, report; 3: identity text; 4: wall mass and load (a 3
// reads with no dead-weight walls, so states prepared before them still continue).
constexpr std::uint32_t kVersion = 5;
constexpr std::uint32_t kOldestVersion = 3;

struct Out {
  std::ofstream& f;
  std::uint32_t version = kVersion;
  template <class T> void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    f.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T, class A> void vec(const std::vector<T, A>& v) {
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
  std::uint32_t version = kVersion; // the file's, from its header
  template <class T> void pod(T& v) {
    f.read(reinterpret_cast<char*>(&v), sizeof v);
    if (!f)
      fail(path, "truncated checkpoint");
  }
  template <class T, class A> void vec(std::vector<T, A>& v) {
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
    if (n > (1ull << 30))
      fail(path, "corrupt checkpoint (text size)");
    s.resize(n);
    f.read(s.data(), static_cast<std::streamsize>(n));
    if (!f)
      fail(path, "truncated checkpoint");
  }
};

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
  if (io.version >= 4)
    io.pod(w.mass), io.pod(w.load);
  io.vec(w.cand), io.vec(w.fs), io.vec(w.mr), io.vec(w.cand_id);
}

template <class IO, class R> void progress(IO& io, R& r) {
  io.pod(r.step), io.pod(r.frames), io.pod(r.next_frame), io.pod(r.next_series), io.pod(r.next_checkpoint);
  io.pod(r.stage), io.pod(r.stage_entered), io.pod(r.stage_t0);
  if (io.version >= 5) // (older: counted again from the resume, so the stage could end at another step)
    io.pod(r.in_stage);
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

void save(const std::string& path, const Engine& e, const RunProgress& r, std::uint64_t h, const std::string& identity) {
  AtomicPath out(path);
  {
    std::ofstream f(out.tmp(), std::ios::binary);
    Out o{f};
    o.pod(kMagic);
    o.pod(kVersion);
    o.pod(h);
    o.str(identity);
    Engine& m = const_cast<Engine&>(e); // the templates take non-const; nothing is changed
    particles(o, m.p);
    neighbors(o, m.nl);
    o.pod(static_cast<std::uint64_t>(e.walls.size()));
    for (auto& w : m.walls)
      wall(o, w);
    o.vec(const_cast<std::vector<contact::Bond>&>(e.bonds())); // (the records made current)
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

// The first line where two identity texts differ ("" when they agree).
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  for (std::string la, lb;;) {
    const bool ga = static_cast<bool>(std::getline(sa, la)), gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb)
      return "";
    if (la != lb || ga != gb)
      return "the state has '" + (ga ? la : std::string("(nothing)")) + "', this scene '" +
             (gb ? lb : std::string("(nothing)")) + "'";
  }
}

// The header: magic, version, the identity's hash and text.
std::uint64_t header(In& i, const std::string& path, std::string& identity) {
  std::uint64_t magic = 0, h = 0;
  std::uint32_t ver = 0;
  i.pod(magic);
  if (magic != kMagic)
    fail(path, "not an interlock checkpoint");
  i.pod(ver);
  if (ver < kOldestVersion || ver > kVersion)
    fail(path, "checkpoint version", std::to_string(ver), "not readable by this build");
  i.version = ver;
  i.pod(h);
  i.str(identity);
  return h;
}

// `check` sees the stored hash and identity before anything else is read.
template <class Check> void load(const std::string& path, Engine& e, RunProgress& r, Check&& check) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    fail(path, "no checkpoint to resume from");
  In i{f, path};
  std::string identity;
  const std::uint64_t h = header(i, path, identity);
  check(h, identity);
  particles(i, e.p);
  neighbors(i, e.nl);
  e.nl.forget_derived(); // filled again by the next pair loop
  std::uint64_t n = 0;
  i.pod(n);
  e.walls.resize(n);
  for (auto& w : e.walls)
    wall(i, w);
  i.vec(e.edit_bonds());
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

} // namespace

void save_checkpoint(const std::string& path, const Engine& e, const RunProgress& r, const std::string& scene_text) {
  save(path, e, r, fnv1a(scene_text), "");
}

void load_checkpoint(const std::string& path, Engine& e, RunProgress& r, const std::string& scene_text) {
  load(path, e, r, [&](std::uint64_t h, const std::string&) {
    if (h != fnv1a(scene_text))
      fail(path, "checkpoint of a different scene: the scene file changed since the run started");
  });
}

void save_state(const std::string& path, const Engine& e, const RunProgress& r, const std::string& identity) {
  save(path, e, r, fnv1a(identity), identity);
}

std::string state_identity(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    fail(path, "no prepared state (start_from): the file does not exist");
  In i{f, path};
  std::string identity;
  header(i, path, identity);
  if (identity.empty())
    fail(path, "a checkpoint, not a prepared state (save_state)");
  return identity;
}

void load_state(const std::string& path, Engine& e, RunProgress& r, const std::string& identity) {
  load(path, e, r, [&](std::uint64_t h, const std::string& stored) {
    if (stored.empty())
      fail(path, "a checkpoint, not a prepared state (save_state)");
    if (h != fnv1a(identity))
      fail(path, "prepared by a different scene: " + first_difference(stored, identity));
  });
}

} // namespace interlock::solver
