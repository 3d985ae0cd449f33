#include "interlock/postproc/analyses.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/postproc/fields.hpp"
#include "interlock/postproc/grid_analyses.hpp"
#include "interlock/postproc/output.hpp"
#include "interlock/postproc/porosity.hpp"
#include "interlock/postproc/resistance.hpp"
#include "interlock/postproc/roses.hpp"
#include "interlock/postproc/shear_band.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>

namespace interlock::postproc {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string out(const Options& o, const std::string& name) {
  std::filesystem::create_directories(o.out_dir);
  return (std::filesystem::path(o.out_dir) / name).string();
}

// The index of stage `name` in a protocol run's series; throws naming the stages it has.
double stage_index(const Series& s, const std::string& name) {
  const auto it = std::find(s.stages.begin(), s.stages.end(), name);
  if (it == s.stages.end()) {
    std::string known;
    for (const auto& n : s.stages)
      known += (known.empty() ? "" : ", ") + n;
    fail("command line", "--stage", name,
         s.stages.empty() ? "the run has no stages (plain scenes have none)" : "no such stage (the run has: " + known + ")");
  }
  return static_cast<double>(it - s.stages.begin());
}

// The frames an analysis compares: the reference (what displacements and strains are measured
// from) and the measured one. Without --stage: frame 0 and --frame / --time / the last. With
// --stage NAME: the frame that opens the stage (the one that closed the stage before it; every
// stage of a protocol run ends with a frame) and, unless --frame / --time say otherwise, the one
// that closes it.
struct Span {
  size_t ref = 0, at = 0;
};
Span pick_span(const RunFile& r, const Options& o) {
  if (r.frames() == 0)
    fail(r.path(), "the run has no frames");
  Span sp;
  sp.at = r.frames() - 1;
  if (!o.stage.empty()) {
    const Series s = r.series();
    const double idx = stage_index(s, o.stage);
    const auto stage = s.column("stage [-]", r.path()), time = s.column("time", r.path());
    double t0 = NAN, t1 = NAN;
    for (size_t q = 0; q < stage.size(); ++q)
      if (stage[q] == idx) {
        t0 = std::isnan(t0) ? time[q] : t0;
        t1 = time[q];
      }
    if (std::isnan(t0))
      fail(r.path(), "stage", o.stage, "the stage logged no rows");
    const double eps = 1e-9 * std::max(1.0, std::abs(t1));
    for (size_t k = 0; k < r.frames() && r.frame_time(k) <= t0 + eps; ++k)
      sp.ref = k;
    for (size_t k = r.frames(); k-- > sp.ref;)
      if (r.frame_time(k) >= t1 - eps)
        sp.at = k;
  }
  if (o.time >= 0)
    sp.at = r.frame_at(o.time);
  if (o.frame >= 0) {
    if (static_cast<size_t>(o.frame) >= r.frames())
      fail(r.path(), "--frame", std::to_string(o.frame),
           "no such frame (the run has " + std::to_string(r.frames()) + ")");
    sp.at = static_cast<size_t>(o.frame);
  }
  if (sp.at < sp.ref)
    fail("command line", "--frame/--time", fmt::format("frame {} (t = {:g} s)", sp.at, r.frame_time(sp.at)),
         fmt::format("before the stage's first frame {} (t = {:g} s)", sp.ref, r.frame_time(sp.ref)));
  return sp;
}
size_t pick_frame(const RunFile& r, const Options& o) { return pick_span(r, o).at; }

// The reference frame, with the grid's spheres in it (a protocol inserts its grid during the
// preparation: frame 0 may not hold it yet).
Frame grid_reference(const RunFile& r, const GridTags& g, size_t ref) {
  Frame f = r.frame(ref);
  if (static_cast<size_t>(g.first_id) + g.tags.size() > f.pos.size())
    fail(r.path(), "frame", std::to_string(ref),
         fmt::format("holds no grid '{}' yet (t = {:g} s): measure from a later stage with --stage", g.name, f.time));
  return f;
}

// What a table's first comment says of the frames compared.
std::string span_text(const RunFile& r, const Span& sp) {
  return fmt::format("frame {} at t = {:g} s against frame {} at t = {:g} s", sp.at, r.frame_time(sp.at), sp.ref,
                     r.frame_time(sp.ref));
}

Family family_of(const std::string& s) {
  if (s == "MD")
    return Family::MD;
  if (s == "CMD")
    return Family::CMD;
  if (s == "diagA")
    return Family::DiagA;
  if (s == "diagB")
    return Family::DiagB;
  fail("command line", "--family", s, "not one of: MD, CMD, diagA, diagB");
}

void emit(std::vector<std::string>& w, const std::string& p) { w.push_back(p); }

void run_rib_strain(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  const GridTags g = r.grid(o.grid);
  const Span sp = pick_span(r, o);
  const size_t k = sp.at;
  const auto rows = rib_strain(g, grid_reference(r, g, sp.ref), r.frame(k), family_of(o.family));
  Table t;
  t.header = {"rib [-]", "x0 [m]", "u [-]", "strain [-]", "edge [-]"};
  t.comments = {fmt::format("{}; local strain of along-rib bonds, {} ribs", span_text(r, sp), o.family)};
  for (const auto& x : rows)
    t.rows.push_back({static_cast<double>(x.rib), x.x0, x.u, x.strain, x.place == "edge" ? 1.0 : 0.0});
  const auto csv = out(o, "rib_strain.csv");
  write_csv(csv, t);
  emit(w, csv);
  const auto png = out(o, "rib_strain.png");
  write_lines(png, t, {{"rib middles", 1, 3, "4=0"}, {"rib edges", 1, 3, "4=1"}},
              fmt::format("local strain along {} ribs, t = {:g} s", o.family, r.frame_time(k)), "points");
  emit(w, png);
}

void run_junction_strain(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  const GridTags g = r.grid(o.grid);
  const Span sp = pick_span(r, o);
  const size_t k = sp.at;
  const auto rows = junction_strain(g, grid_reference(r, g, sp.ref), r.frame(k), family_of(o.family));
  Table t;
  t.header = {"line [-]", "x0 [m]", "strain [-]"};
  t.comments = {span_text(r, sp) + "; mean strain between junctions"};
  for (const auto& x : rows)
    t.rows.push_back({static_cast<double>(x.line), x.x0, x.strain});
  const auto csv = out(o, "junction_strain.csv");
  write_csv(csv, t);
  emit(w, csv);
  const auto png = out(o, "junction_strain.png");
  write_lines(png, t, {{"all lines", 1, 2, ""}}, "mean strain between consecutive junctions", "linespoints");
  emit(w, png);
}

void run_rib_rotation(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  const GridTags g = r.grid(o.grid);
  const Span sp = pick_span(r, o);
  const size_t k = sp.at;
  const auto rows = rib_rotation(g, grid_reference(r, g, sp.ref), r.frame(k));
  Table t;
  t.header = {"rib [-]", "family [-]", "x0 [m]", "y0 [m]", "in_plane_rotation [deg]",
              "out_of_plane_rotation [deg]", "bending_deflection [m]"};
  t.comments = {span_text(r, sp) + "; family 1 MD, 2 CMD, 3 diagA, 4 diagB"};
  for (const auto& x : rows)
    t.rows.push_back({static_cast<double>(x.rib), static_cast<double>(x.family), x.x0, x.y0,
                      x.in_plane_deg, x.out_of_plane_deg, x.deflection});
  const auto csv = out(o, "rib_rotation.csv");
  write_csv(csv, t);
  emit(w, csv);
  const auto png = out(o, "rib_rotation.png");
  write_lines(png, t, {{"transverse ribs: bending deflection", 2, 6, "1=2"}},
              "bending deflection of transverse ribs against position", "points");
  emit(w, png);
}

void run_roses(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  const size_t k = pick_frame(r, o);
  const Frame f = r.frame(k);
  if (f.cids.empty())
    fail(r.path(), "frame", std::to_string(k), "the frame has no contacts");
  const RoseFit fit = fit_roses(select_contacts(f, o.contacts, o.z_lo, o.z_hi), o.plane, o.bin_deg);
  const auto csv = out(o, "roses.csv");
  write_rose_table(csv, fit);
  emit(w, csv);
  const auto png = out(o, "roses.png");
  write_rose_figure(png, fit, fmt::format("{} contacts, plane {}, t = {:g} s", o.contacts, o.plane, r.frame_time(k)));
  emit(w, png);
  if (!o.quiet)
    std::cout << fmt::format("roses: {} contacts; a_c = {:.4f}, theta_c = {:.2f} deg; a_n = {:.4f}, "
                             "theta_n = {:.2f} deg, f0 = {:.5g} N\n",
                             fit.contacts, fit.ac, fit.theta_c * 180 / kPi, fit.an,
                             fit.theta_n * 180 / kPi, fit.f0);
}

void run_shear_band(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  const Span sp = pick_span(r, o);
  const size_t k = sp.at;
  const Frame f0 = r.frame(sp.ref), f = r.frame(k);
  BandInput in;
  double gz = 0, d = 0;
  int ng = 0, nd = 0;
  for (size_t i = 0; i < f0.pos.size(); ++i) { // spheres come later, never go: f0's are f's first
    if (f.flags[i] & 2) {
      gz += f0.pos[i][2];
      ++ng;
      continue;
    }
    if (f.flags[i] & 1)
      continue; // fixed spheres
    in.z.push_back(f0.pos[i][2]);
    in.dx.push_back(f.pos[i][0] - f0.pos[i][0]);
    d += 2 * f.radius[i];
    ++nd;
  }
  double grid_z = o.grid_z;
  if (std::isnan(grid_z)) {
    if (ng == 0)
      fail(r.path(), "no grid in the run: give --grid-z");
    grid_z = gz / ng;
  }
  const double s = o.unit == "mm" ? 1e-3 : o.unit == "m" ? 1.0 : -1;
  if (s < 0)
    fail("command line", "--unit", o.unit, "not one of: mm, m");
  const BandResult b = shear_band(in, grid_z, o.slice, o.threshold, s, o.unit);
  const double d50 = o.d50 > 0 ? o.d50 : (nd ? d / nd : 1);
  Table t;
  t.header = {"z [" + o.unit + "]", "mean_dx [" + o.unit + "]"};
  t.comments = {fmt::format("{}; threshold {:g} 1/{}; grid at {:.4g} {}", span_text(r, sp), o.threshold, o.unit, b.grid_z, o.unit),
                fmt::format("band: lower {:.4g}, upper {:.4g}, thickness {:.4g} {} = {:.3f} D50 "
                            "(upper part {:.4g} = {:.3f} D50, lower part {:.4g} = {:.3f} D50; D50 {:.4g} {})",
                            b.lower, b.upper, b.thickness, o.unit, b.thickness * s / d50, b.upper_part,
                            b.upper_part * s / d50, b.lower_part, b.lower_part * s / d50, d50 / s, o.unit)};
  for (size_t i = 0; i < b.z_bin.size(); ++i)
    t.rows.push_back({b.z_bin[i], b.profile[i]});
  const auto csv = out(o, "shear_band.csv");
  write_csv(csv, t);
  emit(w, csv);
  Table c;
  c.header = {"z [" + o.unit + "]", "curvature [1/" + o.unit + "]"};
  for (size_t i = 0; i < b.z_fine.size(); ++i)
    c.rows.push_back({b.z_fine[i], b.curvature[i]});
  const auto ccsv = out(o, "shear_band_curvature.csv");
  write_csv(ccsv, c);
  emit(w, ccsv);
  Table both;
  for (size_t i = 0; i < b.z_bin.size(); ++i)
    both.rows.push_back({b.profile[i], b.z_bin[i], NAN, NAN});
  for (size_t i = 0; i < b.z_fine.size(); ++i)
    both.rows.push_back({NAN, NAN, b.curvature[i], b.z_fine[i]});
  both.header = {"displacement [" + o.unit + "]", "z [" + o.unit + "]", "curvature [1/" + o.unit + "]", "z [" + o.unit + "]"};
  const auto png = out(o, "shear_band.png");
  write_lines(png, both, {{"mean displacement", 0, 1, "", false}, {"curvature (top axis)", 2, 3, "", true}},
              fmt::format("shear band {:.3g} {} ({:.2f} D50): edges {:.3g} / {:.3g} {}", b.thickness,
                          o.unit, b.thickness * s / d50, b.lower, b.upper, o.unit), "lines");
  emit(w, png);
  if (!o.quiet)
    std::cout << "shear-band: " << t.comments[1] << "\n";
}

void run_porosity(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  const size_t k = pick_frame(r, o);
  const Frame f = r.frame(k);
  // The aggregate's extent (free spheres, not the grid's) bounds the region's open sides.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, rmin = 1e300;
  std::vector<Vec3> c;
  std::vector<double> rad;
  std::vector<std::int8_t> grid;
  for (size_t i = 0; i < f.pos.size(); ++i) {
    if ((f.flags[i] & 1) && !(f.flags[i] & 2))
      continue; // fixed spheres (a platen, a clamp's) are not the specimen
    c.push_back(f.pos[i]);
    rad.push_back(f.radius[i]);
    grid.push_back((f.flags[i] & 2) ? 1 : 0);
    if (grid.back())
      continue;
    rmin = std::min(rmin, f.radius[i]);
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], f.pos[i][d] - f.radius[i]);
      hi[d] = std::max(hi[d], f.pos[i][d] + f.radius[i]);
    }
  }
  if (rmin == 1e300)
    fail(r.path(), "frame", std::to_string(k), "holds no aggregate spheres");
  auto side = [](double given, double extent) { return std::abs(given) < 1e299 ? given : extent; };
  PorosityRegion g{side(o.x_lo, lo[0]), side(o.x_hi, hi[0]), side(o.y_lo, lo[1]), side(o.y_hi, hi[1]),
                   side(o.z_lo, lo[2]), side(o.z_hi, hi[2]), o.cyl_radius};
  // An eighth of the smallest radius, coarser only to keep the lattice to 2e8 points (a paper-size box).
  const double volume = (g.x1 - g.x0) * (g.y1 - g.y0) * (g.z1 - g.z0);
  const double voxel = o.voxel > 0 ? o.voxel : std::max(0.125 * rmin, std::cbrt(std::max(0.0, volume) / 2e8));
  const PorosityProfile p = porosity_profile(c, rad, grid, g, o.slice, voxel);
  Table t;
  t.header = {"z_lo [m]", "z_hi [m]", "z [m]", "solid_fraction [-]", "porosity [-]", "grid_solid_fraction [-]"};
  t.comments = {fmt::format("frame {} at t = {:g} s; region x {:.6g}..{:.6g}, y {:.6g}..{:.6g}, z {:.6g}..{:.6g} m{}", k,
                            f.time, g.x0, g.x1, g.y0, g.y1, g.z0, g.z1,
                            g.radius > 0 ? fmt::format(", within radius {:.6g} m of its centre line", g.radius) : ""),
                fmt::format("the spheres' union tested at {} points {:.4g} mm apart; aggregate solid fraction over the region "
                            "{:.4f} (porosity {:.4f})", p.points, voxel * 1e3, p.solid_all, 1 - p.solid_all)};
  for (size_t s = 0; s < p.z_lo.size(); ++s)
    t.rows.push_back({p.z_lo[s], p.z_hi[s], 0.5 * (p.z_lo[s] + p.z_hi[s]), p.solid[s], 1 - p.solid[s], p.grid_solid[s]});
  const auto csv = out(o, "porosity.csv");
  write_csv(csv, t);
  emit(w, csv);
  const auto png = out(o, "porosity.png");
  write_lines(png, t, {{"aggregate", 3, 2, ""}, {"grid", 5, 2, ""}},
              fmt::format("solid fraction against height, t = {:g} s (aggregate {:.3f} over the region)", f.time, p.solid_all),
              "linespoints");
  emit(w, png);
  if (!o.quiet)
    std::cout << "porosity: " << t.comments[1] << "\n";
}

void run_resistance(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  const GridTags g = r.grid(o.grid);
  const Series s = r.series();
  if (o.total_series.empty())
    fail("command line", "--total-series", "", "name the series of the total shear force");
  const auto time = s.column("time", r.path());
  const auto clamp = s.column(o.clamp_series.empty() ? "grid." + g.name + ".clamp_fx" : o.clamp_series, r.path());
  const auto total = s.column(o.total_series, r.path());
  Table t;
  t.header = {"time [s]", "PR_g [N]", "FR_gs [N]", "FR_s [N]", "total [N]", "PR_g_share [-]",
              "FR_gs_share [-]", "FR_s_share [-]"};
  t.comments = {fmt::format("shear along +x; forces on the grid; alpha_c = {:g} deg; transverse ribs = CMD", o.alpha_c_deg)};
  // Over the stage's frames with --stage, else over all; frames without the grid are left out.
  const Span sp = o.stage.empty() ? Span{0, r.frames() - 1} : pick_span(r, o);
  std::vector<char> rib;
  for (size_t k = sp.ref; k <= sp.at && k < r.frames(); ++k) {
    const Frame f = r.frame(k);
    if (static_cast<size_t>(g.first_id) + g.tags.size() > f.pos.size())
      continue; // not inserted yet
    rib.assign(f.pos.size(), 0);
    for (size_t i = 0; i < g.tags.size(); ++i)
      rib[g.first_id + i] = g.tags[i].kind == ElementKind::Rib && g.tags[i].family == Family::CMD;
    size_t row = 0;
    double best = 1e300;
    for (size_t q = 0; q < time.size(); ++q)
      if (std::abs(time[q] - f.time) < best) {
        best = std::abs(time[q] - f.time);
        row = q;
      }
    const Resistance x = resistance(f, rib, o.alpha_c_deg * kPi / 180, clamp.empty() ? 0 : clamp[row],
                                    total.empty() ? 0 : total[row]);
    const double tot = x.total != 0 ? x.total : 1;
    t.rows.push_back({f.time, x.pr_g, x.fr_gs, x.fr_s, x.total, x.pr_g / tot, x.fr_gs / tot, x.fr_s / tot});
  }
  if (t.rows.empty())
    fail(r.path(), "no frame holds the grid '" + g.name + "'");
  const auto csv = out(o, "resistance.csv");
  write_csv(csv, t);
  emit(w, csv);
  const auto png = out(o, "resistance.png");
  write_lines(png, t, {{"PR_g", 0, 1, ""}, {"FR_gs", 0, 2, ""}, {"FR_s", 0, 3, ""}, {"total", 0, 4, ""}},
              "resistance components (seed 001)", "linespoints", "force along the shear [N]");
  emit(w, png);
}

void run_fields(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  const Span sp = pick_span(r, o);
  const size_t k = sp.at;
  if (o.field == "section") {
    const auto rows = section_displacement(r.frame(sp.ref), r.frame(k), o.section_y, o.section_half);
    Table t;
    t.header = {"id [-]", "x [m]", "z [m]", "dx [m]", "dz [m]", "rotation_y [rad]"};
    for (const auto& x : rows)
      t.rows.push_back({static_cast<double>(x.id), x.x, x.z, x.dx, x.dz, x.rot_y});
    const auto csv = out(o, "section_displacement.csv");
    write_csv(csv, t);
    emit(w, csv);
    const auto png = out(o, "section_displacement.png");
    write_lines(png, t, {{"particles", 1, 2, ""}}, fmt::format("particles in the section y = {:g} m", o.section_y), "points");
    emit(w, png);
  } else if (o.field == "wall") {
    const auto bins = wall_force_profile(r.frame(k), o.wall, o.height_bin);
    Table t;
    t.header = {"z [m]", "normal_force [N]", "contacts [-]"};
    for (const auto& b : bins)
      t.rows.push_back({b.z, b.force, static_cast<double>(b.contacts)});
    const auto csv = out(o, "wall_force_profile.csv");
    write_csv(csv, t);
    emit(w, csv);
    const auto png = out(o, "wall_force_profile.png");
    write_lines(png, t, {{"contact force", 1, 0, ""}}, fmt::format("contact force on wall {} against height", o.wall));
    emit(w, png);
  } else if (o.field == "plate") {
    Table t;
    t.header = {"time [s]", "settlement [m]", "tilt [deg]"};
    const Frame f0 = r.frame(sp.ref);
    for (size_t q = sp.ref; q <= (o.stage.empty() ? r.frames() - 1 : sp.at); ++q) {
      const auto m = plate_motion(f0, r.frame(q), o.plate_body);
      t.rows.push_back({r.frame_time(q), m.settlement, m.tilt_deg});
    }
    const auto csv = out(o, "plate_motion.csv");
    write_csv(csv, t);
    emit(w, csv);
    const auto png = out(o, "plate_motion.png");
    write_lines(png, t, {{"settlement", 0, 1, ""}}, "plate settlement");
    emit(w, png);
  } else {
    fail("command line", "--field", o.field, "not one of: section, wall, plate");
  }
}

void run_curves(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  if (o.x_series.empty() || o.y_series.empty())
    fail("command line", "--x/--y", "", "name two series (see the run's /series names)");
  const Series s = r.series();
  const auto x = s.column(o.x_series, r.path()), y = s.column(o.y_series, r.path());
  if (x.empty())
    fail(r.path(), "the run's series are empty");
  Table t;
  auto with_unit = [](const std::string& n) { return n.find(" [") == std::string::npos ? n + " [-]" : n; };
  const std::string& xn = s.full_name(o.x_series, r.path());
  const std::string& yn = s.full_name(o.y_series, r.path());
  t.header = {with_unit(xn), with_unit(yn)};
  std::vector<double> stage;
  double keep = -1;
  if (!o.stage.empty()) {
    keep = stage_index(s, o.stage);
    stage = s.column("stage [-]", r.path());
  }
  for (size_t k = 0; k < x.size(); ++k)
    if (keep < 0 || stage[k] == keep)
      t.rows.push_back({x[k], y[k]});
  if (t.rows.empty())
    fail(r.path(), "stage", o.stage, "the stage logged no rows");
  const auto csv = out(o, "curve.csv");
  write_csv(csv, t);
  emit(w, csv);
  const auto png = out(o, "curve.png");
  write_lines(png, t, {{yn, 0, 1, ""}}, yn + " against " + xn, "lines");
  emit(w, png);
}

void run_report(const RunFile& r, const Options& o, std::vector<std::string>& w) {
  const auto rep = r.report();
  if (rep.empty())
    fail(r.path(), "the run has no /report (plain scenes have none; protocols write one)");
  const auto csv = out(o, "report.csv");
  AtomicPath a(csv);
  {
    std::ofstream f(a.tmp());
    f << "# figures measured by the run's stages: " << r.path() << "\nfigure,value\n";
    for (const auto& [k, v] : rep)
      f << k << "," << fmt::format("{:.9g}", v) << "\n";
  }
  a.commit();
  emit(w, csv);
  if (!o.quiet)
    for (const auto& [k, v] : rep)
      std::cout << fmt::format("{:<48} {:.6g}\n", k, v);
}

} // namespace

const std::vector<Analysis>& analyses() {
  static const std::vector<Analysis> a = {
      {"rib-strain", "local bond strain along ribs, middles and edges (seed 000 Fig. 6)", run_rib_strain},
      {"junction-strain", "mean strain between consecutive junctions (seed 000 Fig. 7)", run_junction_strain},
      {"rib-rotation", "rib rotations and transverse-rib bending deflection (seed 000 Fig. 7, seed 001 Fig. 11)", run_rib_rotation},
      {"roses", "contact-normal and normal-force roses with 2nd-order Fourier fits, fabric tensor", run_roses},
      {"shear-band", "displacement profile, spline curvature, band edges and thickness (seeds 000, 001)", run_shear_band},
      {"resistance", "PR_g, FR_gs, FR_s and their shares over the test (seed 001 eqs 18-19)", run_resistance},
      {"porosity", "solid fraction and porosity in horizontal slices, aggregate and grid (a prepared specimen's homogeneity)", run_porosity},
      {"fields", "section displacements, wall force against height, plate settlement and tilt (seed 002)", run_fields},
      {"curves", "any logged series against any other", run_curves},
      {"report", "the figures a protocol run measured (density, peak force, J2%, ...) as CSV", run_report},
  };
  return a;
}

} // namespace interlock::postproc
