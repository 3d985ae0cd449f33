#include "interlock/core/run_io.hpp"

#include "interlock/core/error.hpp"
#include "interlock/core/h5.hpp"

#include <fmt/format.h>

namespace interlock {
namespace {

std::vector<double> flat(const std::vector<Vec3>& v, size_t n) {
  std::vector<double> out;
  out.reserve(3 * n);
  for (const auto& p : v)
    out.insert(out.end(), p.begin(), p.end());
  out.resize(3 * n, 0.0);
  return out;
}

std::vector<Vec3> v3(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

std::vector<std::int32_t> flat2(const std::vector<std::array<std::int32_t, 2>>& v) {
  std::vector<std::int32_t> out;
  for (const auto& p : v)
    out.insert(out.end(), p.begin(), p.end());
  return out;
}

std::vector<std::array<std::int32_t, 2>> pairs(const std::vector<std::int32_t>& v) {
  std::vector<std::array<std::int32_t, 2>> out(v.size() / 2);
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = {v[2 * i], v[2 * i + 1]};
  return out;
}

template <class T> std::vector<T> sized(std::vector<T> v, size_t n, T fill) {
  v.resize(n, fill);
  return v;
}

} // namespace

std::string frame_group(long index) { return fmt::format("/frames/{:06d}", index); }

void write_run_frame(H5File& f, long index, const RunFrame& fr) {
  const std::string g = frame_group(index);
  f.remove(g);
  f.group(g);
  f.attr(g, "time", fr.time);
  f.attr(g, "step", fr.step);
  const size_t n = fr.pos.size();
  std::vector<std::int32_t> id(n);
  for (size_t k = 0; k < n; ++k)
    id[k] = static_cast<std::int32_t>(k);
  f.write(g + "/spheres/id", id);
  f.write(g + "/spheres/position", flat(fr.pos, n), 3);
  f.write(g + "/spheres/velocity", flat(fr.vel, n), 3);
  f.write(g + "/spheres/omega", flat(fr.omega, n), 3);
  f.write(g + "/spheres/rotation", flat(fr.rot, n), 3);
  f.write(g + "/spheres/radius", sized(fr.radius, n, 0.0));
  f.write(g + "/spheres/material", sized(fr.material, n, 0));
  f.write(g + "/spheres/body", sized(fr.body, n, -1));
  f.write(g + "/spheres/flags", sized(fr.flags, n, std::int8_t{0}));
  const size_t c = fr.cids.size();
  f.write(g + "/contacts/ids", flat2(fr.cids), 2);
  f.write(g + "/contacts/kind", sized(fr.ckind, c, std::int8_t{0}));
  f.write(g + "/contacts/point", flat(fr.cpoint, c), 3);
  f.write(g + "/contacts/normal", flat(fr.cnormal, c), 3);
  f.write(g + "/contacts/fn", sized(fr.cfn, c, 0.0));
  f.write(g + "/contacts/fs", flat(fr.cfs, c), 3);
  const size_t b = fr.bids.size();
  f.write(g + "/bonds/ids", flat2(fr.bids), 2);
  f.write(g + "/bonds/class", sized(fr.bclass, b, std::int8_t{0}));
  f.write(g + "/bonds/broken", sized(fr.bbroken, b, std::int8_t{0}));
  f.write(g + "/bonds/strain", sized(fr.bstrain, b, 0.0));
  f.write(g + "/bonds/fn", sized(fr.bfn, b, 0.0));
  f.write(g + "/bonds/fs", flat(fr.bfs, b), 3);
  f.write(g + "/bonds/mt", sized(fr.bmt, b, 0.0));
  f.write(g + "/bonds/mb", flat(fr.bmb, b), 3);
  f.write(g + "/walls/point", flat(fr.wpoint, fr.wpoint.size()), 3);
  f.write(g + "/walls/force", flat(fr.wforce, fr.wpoint.size()), 3);
}

RunFrame read_run_frame(const H5File& f, long index) { return read_run_frame(f, frame_group(index)); }

std::vector<std::string> run_frame_groups(const H5File& f) {
  std::vector<std::string> out;
  for (const auto& m : f.members("/frames"))
    if (m.size() == 6 && m.find_first_not_of("0123456789") == std::string::npos)
      out.push_back("/frames/" + m); // name order is index order at six digits
  return out;
}

RunFrame read_run_frame(const H5File& f, const std::string& g) {
  if (!f.exists(g))
    fail(f.path(), "missing group " + g);
  RunFrame fr;
  fr.time = f.attr_number(g, "time");
  fr.step = f.has_attr(g, "step") ? f.attr_number(g, "step") : 0;
  fr.pos = v3(f.read_f64(g + "/spheres/position"));
  fr.vel = v3(f.read_f64(g + "/spheres/velocity"));
  fr.omega = v3(f.read_f64(g + "/spheres/omega"));
  fr.rot = v3(f.read_f64(g + "/spheres/rotation"));
  fr.radius = f.read_f64(g + "/spheres/radius");
  fr.material = f.read_i32(g + "/spheres/material");
  fr.body = f.read_i32(g + "/spheres/body");
  fr.flags = f.read_i8(g + "/spheres/flags");
  fr.cids = pairs(f.read_i32(g + "/contacts/ids"));
  fr.ckind = f.read_i8(g + "/contacts/kind");
  fr.cpoint = v3(f.read_f64(g + "/contacts/point"));
  fr.cnormal = v3(f.read_f64(g + "/contacts/normal"));
  fr.cfn = f.read_f64(g + "/contacts/fn");
  fr.cfs = v3(f.read_f64(g + "/contacts/fs"));
  fr.bids = pairs(f.read_i32(g + "/bonds/ids"));
  fr.bclass = f.read_i8(g + "/bonds/class");
  fr.bbroken = f.read_i8(g + "/bonds/broken");
  fr.bstrain = f.read_f64(g + "/bonds/strain");
  fr.bfn = f.read_f64(g + "/bonds/fn");
  fr.bfs = v3(f.read_f64(g + "/bonds/fs"));
  fr.bmt = f.read_f64(g + "/bonds/mt");
  fr.bmb = v3(f.read_f64(g + "/bonds/mb"));
  fr.wpoint = v3(f.read_f64(g + "/walls/point"));
  fr.wforce = v3(f.read_f64(g + "/walls/force"));
  const size_t n = fr.pos.size(), c = fr.cids.size(), b = fr.bids.size();
  if (fr.radius.size() != n || fr.flags.size() != n || fr.rot.size() != n || fr.cfn.size() != c ||
      fr.cnormal.size() != c || fr.bstrain.size() != b)
    fail(f.path(), g + ": tables of different lengths");
  return fr;
}

} // namespace interlock
