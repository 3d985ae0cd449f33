#include "interlock/core/specimen_io.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/h5.hpp"

#include <cmath>
#include <sstream>

namespace interlock {
namespace {

const char* kBondColumns =
    "emod kappa lambda_r sigma_c tau_c soft_eps1 soft_eps2 soft_l1 soft_l2 soft_l3";

std::vector<double> bond_rows(const std::array<BondParams, kBondClassCount>& bp) {
  std::vector<double> v;
  for (const auto& b : bp)
    v.insert(v.end(), {b.emod, b.kappa, b.lambda_r, b.sigma_c, b.tau_c, b.soft_eps1, b.soft_eps2,
                       b.soft_l1, b.soft_l2, b.soft_l3});
  return v;
}

std::string class_names() {
  std::string s;
  for (int c = 0; c < kBondClassCount; ++c)
    s += std::string(c ? " " : "") + bond_class_key(static_cast<BondClass>(c));
  return s;
}

template <class T> void expect_size(const std::string& file, const std::string& what,
                                    const std::vector<T>& v, size_t n) {
  if (v.size() != n)
    fail(file, what + " has " + std::to_string(v.size()) + " rows, expected " + std::to_string(n));
}

} // namespace

void write_provenance(H5File& f, const std::string& format, const Provenance& p) {
  f.attr("/", "format", format);
  f.attr("/", "format_version", static_cast<double>(kSpecimenFormatVersion));
  f.group("/provenance");
  f.attr("/provenance", "tool", p.tool);
  f.attr("/provenance", "version", p.version);
  f.attr("/provenance", "command_line", p.command_line);
  f.attr("/provenance", "parameters", p.parameters_toml);
}

Provenance read_provenance(const H5File& f, const std::string& expected_format) {
  if (!f.has_attr("/", "format"))
    fail(f.path(), "not an interlock file (no /@format attribute)");
  const std::string fmt = f.attr_text("/", "format");
  if (fmt != expected_format)
    fail(f.path(), "format", fmt, "expected '" + expected_format + "'");
  const double ver = f.attr_number("/", "format_version");
  if (ver > kSpecimenFormatVersion)
    fail(f.path(), "format_version", std::to_string(ver), "newer than this build understands");
  Provenance p;
  p.tool = f.attr_text("/provenance", "tool");
  p.version = f.attr_text("/provenance", "version");
  p.command_line = f.attr_text("/provenance", "command_line");
  p.parameters_toml = f.attr_text("/provenance", "parameters");
  return p;
}

void write_tag_table(H5File& f, const std::string& p, const std::vector<SphereTags>& tags) {
  std::vector<std::int32_t> element;
  std::vector<std::int8_t> kind, family, lateral, edge, layer, clamp;
  std::vector<double> u;
  for (const auto& t : tags) {
    element.push_back(t.element);
    kind.push_back(static_cast<std::int8_t>(t.kind));
    family.push_back(static_cast<std::int8_t>(t.family));
    u.push_back(t.u);
    lateral.push_back(t.lateral);
    edge.push_back(t.edge ? 1 : 0);
    layer.push_back(static_cast<std::int8_t>(t.layer));
    clamp.push_back(t.clamp ? 1 : 0);
  }
  f.write(p + "/element", element);
  f.write(p + "/kind", kind);
  f.write(p + "/family", family);
  f.write(p + "/u", u);
  f.write(p + "/lateral", lateral);
  f.write(p + "/edge", edge);
  f.write(p + "/layer", layer);
  f.write(p + "/clamp", clamp);
}

std::vector<SphereTags> read_tag_table(const H5File& f, const std::string& p) {
  const auto element = f.read_i32(p + "/element");
  const auto kind = f.read_i8(p + "/kind"), family = f.read_i8(p + "/family"),
             lateral = f.read_i8(p + "/lateral"), edge = f.read_i8(p + "/edge"),
             layer = f.read_i8(p + "/layer"), clamp = f.read_i8(p + "/clamp");
  const auto u = f.read_f64(p + "/u");
  const size_t n = element.size();
  for (size_t m : {kind.size(), family.size(), lateral.size(), edge.size(), layer.size(), clamp.size(), u.size()})
    if (m != n)
      fail(f.path(), p + ": tag tables of different lengths");
  std::vector<SphereTags> out(n);
  for (size_t k = 0; k < n; ++k) {
    auto& t = out[k];
    t.element = element[k];
    t.kind = static_cast<ElementKind>(kind[k]);
    t.family = static_cast<Family>(family[k]);
    t.u = u[k];
    t.lateral = lateral[k];
    t.edge = edge[k] != 0;
    t.layer = static_cast<Layer>(layer[k]);
    t.clamp = clamp[k] != 0;
  }
  return out;
}

void write_element_tables(H5File& f, const std::string& p, const std::vector<Junction>& js,
                          const std::vector<Rib>& ribs) {
  std::vector<double> jc, axis;
  std::vector<std::int32_t> rj;
  std::vector<std::int8_t> rf;
  for (const auto& j : js)
    jc.insert(jc.end(), j.centre.begin(), j.centre.end());
  for (const auto& r : ribs) {
    rf.push_back(static_cast<std::int8_t>(r.family));
    rj.insert(rj.end(), {r.junction_a, r.junction_b});
    axis.insert(axis.end(), {r.start[0], r.start[1], r.start[2], r.end[0], r.end[1], r.end[2]});
  }
  f.write(p + "/junction_centre", jc, 3);
  f.write(p + "/rib_family", rf);
  f.write(p + "/rib_junctions", rj, 2);
  f.write(p + "/rib_axis", axis, 6);
}

void read_element_tables(const H5File& f, const std::string& p, std::vector<Junction>& js,
                         std::vector<Rib>& ribs) {
  const auto jc = f.read_f64(p + "/junction_centre");
  for (size_t j = 0; 3 * j + 2 < jc.size(); ++j)
    js.push_back(Junction{{jc[3 * j], jc[3 * j + 1], jc[3 * j + 2]}});
  const auto rf = f.read_i8(p + "/rib_family");
  const auto rj = f.read_i32(p + "/rib_junctions");
  const auto ax = f.read_f64(p + "/rib_axis");
  if (rj.size() != 2 * rf.size() || ax.size() != 6 * rf.size())
    fail(f.path(), p + ": rib tables disagree in length");
  for (size_t r = 0; r < rf.size(); ++r) {
    Rib rib;
    rib.family = static_cast<Family>(rf[r]);
    rib.junction_a = rj[2 * r];
    rib.junction_b = rj[2 * r + 1];
    rib.start = {ax[6 * r], ax[6 * r + 1], ax[6 * r + 2]};
    rib.end = {ax[6 * r + 3], ax[6 * r + 4], ax[6 * r + 5]};
    ribs.push_back(rib);
  }
}

void write_grid_tags(H5File& f, const std::string& name, int first_id,
                     const std::vector<SphereTags>& tags, const std::vector<Junction>& junctions,
                     const std::vector<Rib>& ribs) {
  const std::string p = "/grids/" + name;
  f.group(p);
  const std::string prev = f.has_attr("/grids", "names") ? f.attr_text("/grids", "names") : "";
  f.attr("/grids", "names", prev.empty() ? name : prev + "\n" + name);
  f.attr(p, "first_id", static_cast<double>(first_id));
  write_tag_table(f, p + "/tags", tags);
  write_element_tables(f, p + "/elements", junctions, ribs);
}

void write_specimen(const std::string& path, const Specimen& s) {
  AtomicPath out(path);
  {
    H5File f = H5File::create(out.tmp());
    write_provenance(f, "interlock.specimen", s.provenance);
    f.attr("/", "grid_type", s.grid_type);

    std::vector<double> pos;
    for (const auto& p : s.spheres.pos)
      pos.insert(pos.end(), p.begin(), p.end());
    f.write("/spheres/position", pos, 3);
    f.write("/spheres/radius", s.spheres.radius);
    write_tag_table(f, "/spheres", s.spheres.tag);
    f.attr("/spheres", "units", "position m, radius m, u -");

    std::vector<std::int32_t> pairs;
    std::vector<std::int8_t> cls;
    for (size_t b = 0; b < s.bonds.size(); ++b) {
      pairs.push_back(s.bonds.pair[b][0]);
      pairs.push_back(s.bonds.pair[b][1]);
      cls.push_back(static_cast<std::int8_t>(s.bonds.cls[b]));
    }
    f.write("/bonds/pairs", pairs, 2);
    f.write("/bonds/class", cls);
    f.write("/bonds/d0", s.bonds.d0);

    f.write("/bond_classes/params", bond_rows(s.bond_params), 10);
    f.attr("/bond_classes", "columns", kBondColumns);
    f.attr("/bond_classes", "classes", class_names());
    f.attr("/bond_classes", "units", "emod Pa, sigma_c Pa, tau_c Pa, others -");

    f.group("/material");
    f.attr("/material", "density", s.material.density);
    f.attr("/material", "contact_emod", s.material.contact_emod);
    f.attr("/material", "contact_kappa", s.material.contact_kappa);
    f.attr("/material", "friction", s.material.friction);
    f.attr("/material", "local_damping", s.material.local_damping);

    write_element_tables(f, "/elements", s.junctions, s.ribs);

    std::string names;
    std::vector<double> values;
    for (const auto& [k, v] : s.checks) {
      names += (names.empty() ? "" : "\n") + k;
      values.push_back(v);
    }
    f.write("/checks/values", values);
    f.attr("/checks", "names", names);
  }
  out.commit();
}

Specimen read_specimen(const std::string& path) {
  const H5File f = H5File::open(path);
  Specimen s;
  s.provenance = read_provenance(f, "interlock.specimen");
  s.grid_type = f.attr_text("/", "grid_type");

  size_t cols = 0;
  const auto pos = f.read_f64("/spheres/position", &cols);
  if (cols != 3)
    fail(path, "/spheres/position must have 3 columns");
  const size_t n = pos.size() / 3;
  const auto radius = f.read_f64("/spheres/radius");
  const auto tags = read_tag_table(f, "/spheres");
  expect_size(path, "/spheres/radius", radius, n);
  expect_size(path, "/spheres tags", tags, n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 p{pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      fail(path, "/spheres/position[" + std::to_string(i) + "]", "nan", "not finite");
    if (!(radius[i] > 0) || !std::isfinite(radius[i]))
      fail(path, "/spheres/radius[" + std::to_string(i) + "]", std::to_string(radius[i]),
           "must be a positive finite radius");
    s.spheres.add(p, radius[i], tags[i]);
  }

  const auto pairs = f.read_i32("/bonds/pairs", &cols);
  if (!pairs.empty() && cols != 2)
    fail(path, "/bonds/pairs must have 2 columns");
  const size_t m = pairs.size() / 2;
  const auto cls = f.read_i8("/bonds/class");
  const auto d0 = f.read_f64("/bonds/d0");
  expect_size(path, "/bonds/class", cls, m);
  expect_size(path, "/bonds/d0", d0, m);
  for (size_t b = 0; b < m; ++b) {
    const auto a = pairs[2 * b], c = pairs[2 * b + 1];
    if (a < 0 || c < 0 || static_cast<size_t>(a) >= n || static_cast<size_t>(c) >= n || a == c)
      fail(path, "/bonds/pairs[" + std::to_string(b) + "]",
           std::to_string(a) + "," + std::to_string(c), "sphere index out of range");
    if (cls[b] < 0 || cls[b] >= kBondClassCount)
      fail(path, "/bonds/class[" + std::to_string(b) + "]", std::to_string(cls[b]),
           "unknown bond class");
    s.bonds.pair.push_back({a, c});
    s.bonds.cls.push_back(static_cast<BondClass>(cls[b]));
    s.bonds.d0.push_back(d0[b]);
  }

  const auto bp = f.read_f64("/bond_classes/params", &cols);
  if (cols != 10 || bp.size() != 10 * kBondClassCount)
    fail(path, "/bond_classes/params must be 6 x 10");
  for (int c = 0; c < kBondClassCount; ++c) {
    const double* r = &bp[10 * c];
    s.bond_params[c] = BondParams{r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9]};
  }
  s.material.density = f.attr_number("/material", "density");
  s.material.contact_emod = f.attr_number("/material", "contact_emod");
  s.material.contact_kappa = f.attr_number("/material", "contact_kappa");
  s.material.friction = f.attr_number("/material", "friction");
  s.material.local_damping = f.attr_number("/material", "local_damping");

  read_element_tables(f, "/elements", s.junctions, s.ribs);
  for (size_t i = 0; i < n; ++i) {
    const auto& t = s.spheres.tag[i];
    const size_t lim = t.kind == ElementKind::Junction ? s.junctions.size() : s.ribs.size();
    if (t.element < 0 || static_cast<size_t>(t.element) >= lim)
      fail(path, "/spheres/element[" + std::to_string(i) + "]", std::to_string(t.element),
           "no such junction or rib");
  }

  const auto values = f.read_f64("/checks/values");
  std::istringstream names(f.attr_text("/checks", "names"));
  std::string line;
  for (double v : values) {
    std::getline(names, line);
    s.checks.emplace_back(line, v);
  }
  return s;
}

} // namespace interlock
