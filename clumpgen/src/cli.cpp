#include "interlock/clumpgen/cli.hpp"

#include "interlock/clumpgen/build.hpp"
#include "interlock/clumpgen/export.hpp"
#include "interlock/clumpgen/synth.hpp"
#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/tool.hpp"
#include "interlock/core/version.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <omp.h>

namespace interlock::clumpgen {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> expand_inputs(const std::vector<std::string>& in) {
  std::vector<std::string> out;
  for (const auto& p : in) {
    if (fs::is_directory(p)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(p)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (e.is_regular_file() && (ext == ".stl" || ext == ".obj" || ext == ".ply"))
          found.push_back(e.path().string());
      }
      if (found.empty())
        fail(p, "folder holds no .stl, .obj or .ply mesh");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else {
      out.push_back(p);
    }
  }
  return out;
}

std::uint64_t name_seed(std::uint64_t seed, const std::string& name) {
  std::uint64_t h = 1469598103934665603ull ^ seed;
  for (unsigned char c : name)
    h = (h ^ c) * 1099511628211ull;
  return h;
}

// Output path for one template: the path itself for a single input, else DIR/NAME.ext.
std::string per_template(const std::string& opt, bool many, const std::string& name,
                         const std::string& ext) {
  if (!many)
    return opt;
  fs::create_directories(opt);
  return (fs::path(opt) / (name + ext)).string();
}

// Writes the synth meshes, appending each to `written` (the caller's guard removes them if a
// later one fails).
int synth_main(const std::string& out, int count, const SynthOptions& base,
               std::vector<std::string>& written) {
  if (count < 1)
    fail("command line", "--count", std::to_string(count), "must be at least 1");
  const bool many = count > 1;
  if (!many && fs::path(out).extension() != ".stl")
    fail("command line", "-o", out, "synth writes ASCII STL: name the file *.stl");
  for (int i = 0; i < count; ++i) {
    SynthOptions o = base;
    o.seed = base.seed + static_cast<std::uint64_t>(i);
    const std::string path =
        many ? per_template(out, true, fmt::format("synth_{:03d}", i), ".stl") : out;
    write_stl(path, synth_particle(o));
    written.push_back(path);
  }
  return 0;
}

} // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{"clumpgen: sphere clumps from closed triangle meshes (STL, OBJ, PLY) at a target "
               "volume error E_V = |V_S - V_C| / V_S. Lengths on the command line in mm.",
               "clumpgen"};
  app.set_version_flag("--version", std::string(version()));
  std::vector<std::string> inputs;
  std::string out = "clumps.h5", summary, vtk, png, lammps, xyzr, method = "greedy";
  double fm_tol = 0.1, ev = 0.087, scale = 1, size_mm = 0, min_radius_mm = 0, density = 2650, symdiff = 2;
  int max_spheres = 1000, threads = 1, candidates = 2000;
  std::uint64_t seed = 1;
  bool repair = false, quiet = false;
  app.add_option("inputs", inputs, "mesh files or folders of meshes");
  app.add_option("-o,--output", out, "clump library (HDF5)")->capture_default_str();
  app.add_option("--ev", ev, "target volume error E_V (0 < E_V < 1)")->capture_default_str();
  app.add_option("--method", method, "greedy (default) or fm (Ferellec & McDowell 2010)")
      ->capture_default_str();
  app.add_option("--seed", seed, "random seed (surface samples)")->capture_default_str();
  app.add_option("--max-spheres", max_spheres, "at most this many spheres")->capture_default_str();
  app.add_option("--min-radius", min_radius_mm, "smallest sphere radius, mm (0: 1 % of the "
                                                "equivalent radius)");
  app.add_option("--candidates", candidates, "surface samples for greedy candidates")
      ->capture_default_str();
  app.add_option("--scale", scale, "multiply mesh coordinates by this first")->capture_default_str();
  app.add_option("--size", size_mm, "scale to this equivalent-sphere diameter, mm");
  app.add_flag("--repair", repair, "fill holes and split non-manifold edges instead of failing");
  app.add_option("--fm-tolerance", fm_tol, "fm: pass over surface points within (1 + tol) r of "
                                           "a sphere centre")->capture_default_str();
  app.add_option("--symdiff-factor", symdiff,
                 "fail unless symmetric difference <= factor x E_V target")->capture_default_str();
  app.add_option("--summary", summary, "summary table (CSV), one row per template");
  app.add_option("--threads", threads, "meshes processed in parallel")->capture_default_str();
  app.add_option("--vtk", vtk, "VTK PolyData of mesh and spheres (.vtp; a folder for several)");
  app.add_option("--png", png, "picture of mesh and clump (.png; a folder for several)");
  app.add_option("--lammps", lammps, "LAMMPS molecule file (a folder for several)");
  app.add_option("--density", density, "density for the LAMMPS export, kg/m3")->capture_default_str();
  app.add_option("--xyzr", xyzr, "plain x y z r text (a folder for several)");
  app.add_flag("-q,--quiet", quiet, "no progress");

  auto* synth = app.add_subcommand("synth", "generate angular gravel-like closed meshes (STL)");
  std::string synth_out = "synth.stl";
  int count = 1;
  SynthOptions so;
  double synth_size_mm = 16.8;
  synth->add_option("-o,--output", synth_out, "STL file (a folder with --count > 1)")->capture_default_str();
  synth->add_option("--count", count, "how many particles")->capture_default_str();
  synth->add_option("--seed", so.seed, "random seed")->capture_default_str();
  synth->add_option("--vertices", so.vertices, "points before the hull")->capture_default_str();
  synth->add_option("--elongation", so.elongation, "intermediate / long axis")->capture_default_str();
  synth->add_option("--flatness", so.flatness, "short / intermediate axis")->capture_default_str();
  synth->add_option("--roughness", so.roughness, "radial scatter")->capture_default_str();
  synth->add_option("--size", synth_size_mm, "equivalent-sphere diameter, mm")->capture_default_str();
  synth->add_flag("-q,--quiet", quiet, "no progress");

  if (const int rc = parse_command_line(app, argc, argv, "clumpgen"); rc >= 0)
    return rc;

  return run_guarded("clumpgen", quiet, [&](std::vector<std::string>& written) {
    const std::string cl = "command line";
    if (synth->parsed()) {
      for (const auto& [k, v] : {std::pair{"--elongation", so.elongation}, std::pair{"--flatness", so.flatness}})
        if (!(v > 0 && v <= 1))
          fail(cl, k, fmt::format("{:g}", v), "must be in (0, 1]");
      if (!(synth_size_mm > 0))
        fail(cl, "--size", fmt::format("{:g}", synth_size_mm), "must be positive");
      so.size = synth_size_mm * 1e-3;
      return synth_main(synth_out, count, so, written);
    }
    if (inputs.empty())
      fail(cl, "no input mesh (clumpgen SCAN.stl ... or clumpgen synth; --help)");
    if (!(ev > 0 && ev < 1))
      fail(cl, "--ev", fmt::format("{:g}", ev), "the target volume error must be in (0, 1)");
    if (method != "greedy" && method != "fm")
      fail(cl, "--method", method, "not one of: greedy, fm");
    if (!(scale > 0) || !std::isfinite(scale))
      fail(cl, "--scale", fmt::format("{:g}", scale), "must be positive");
    if (size_mm < 0 || !std::isfinite(size_mm))
      fail(cl, "--size", fmt::format("{:g}", size_mm), "must be positive");
    if (min_radius_mm < 0)
      fail(cl, "--min-radius", fmt::format("{:g}", min_radius_mm), "must not be negative");
    if (max_spheres < 1)
      fail(cl, "--max-spheres", std::to_string(max_spheres), "must be at least 1");
    if (threads < 1)
      fail(cl, "--threads", std::to_string(threads), "must be at least 1");
    const auto files = expand_inputs(inputs);
    const bool many = files.size() > 1;
    check_writable(out, "--output");
    if (!summary.empty())
      check_writable(summary, "--summary");

    BuildOptions bo;
    bo.clump.ev_target = ev;
    bo.clump.method = method;
    bo.clump.max_spheres = max_spheres;
    bo.clump.min_radius = min_radius_mm * 1e-3;
    bo.clump.candidates = candidates;
    bo.clump.symdiff_factor = symdiff;
    bo.clump.fm_tolerance = fm_tol;
    bo.scale = scale;
    bo.size = size_mm * 1e-3;
    bo.repair = repair;

    std::vector<Built> built(files.size());
    std::vector<std::string> errors(files.size());
#pragma omp parallel for schedule(dynamic) num_threads(threads)
    for (long i = 0; i < static_cast<long>(files.size()); ++i) {
      try {
        BuildOptions o = bo;
        o.clump.seed = name_seed(seed, template_name(files[i]));
        built[i] = build_template(files[i], o);
        if (!quiet) {
          const auto& t = built[i].tmpl;
#pragma omp critical
          std::cerr << fmt::format("clumpgen: {}: {} spheres, E_V {:.4f}, symmetric difference "
                                   "{:.4f} V_S, {:.2f} s [{}/{}]\n",
                                   t.name, t.spheres.size(), t.fidelity.ev,
                                   t.fidelity.symdiff / t.volume, built[i].seconds, i + 1,
                                   files.size());
        }
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
    for (const auto& e : errors)
      if (!e.empty())
        throw Error(e);
    for (size_t i = 0; i < built.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (built[i].tmpl.name == built[j].tmpl.name)
          fail(files[i], "template name", built[i].tmpl.name,
               "the same as " + files[j] + "'s: rename one of the files");

    ClumpLibrary lib;
    const std::string cmd = command_line(argc, argv);
    lib.provenance = Provenance{
        "clumpgen", version(), cmd,
        fmt::format("ev = {}\nmethod = \"{}\"\nseed = {}\nmax_spheres = {}\nmin_radius = {} # m\n"
                    "fm_tolerance = {}\ncandidates = {}\nscale = {}\nsize = {} # m\nrepair = {}\nsymdiff_factor = {}\n",
                    ev, method, seed, max_spheres, bo.clump.min_radius, fm_tol, candidates, scale, bo.size,
                    repair, symdiff)};
    for (const auto& b : built)
      lib.templates.push_back(b.tmpl);
    write_clumps(out, lib);
    written.push_back(out);
    for (const auto& b : built) {
      const auto& t = b.tmpl;
      if (!vtk.empty())
        write_clump_vtp(written.emplace_back(per_template(vtk, many, t.name, ".vtp")), t, b.mesh_principal);
      if (!png.empty())
        render_clump_png(written.emplace_back(per_template(png, many, t.name, ".png")), t, b.mesh_principal);
      if (!lammps.empty())
        write_lammps_molecule(written.emplace_back(per_template(lammps, many, t.name, ".mol")), t, density);
      if (!xyzr.empty())
        write_xyzr(written.emplace_back(per_template(xyzr, many, t.name, ".txt")), t);
    }
    if (!summary.empty()) {
      AtomicPath sp(summary);
      {
        std::ofstream f(sp.tmp());
        f << "name,source,faces,spheres,method,ev_target [-],ev [-],outside [V_S],"
             "uncovered [V_S],symdiff [V_S],max_protrusion [mm],volume [mm3],"
             "error_estimate [V_S],time [s]\n";
        for (const auto& b : built) {
          const auto& t = b.tmpl;
          const auto& fi = t.fidelity;
          f << fmt::format("{},{},{},{},{},{},{:.5f},{:.5f},{:.5f},{:.5f},{:.4f},{:.6g},{:.2e},{:.3f}\n",
                           t.name, t.source, b.report.faces, t.spheres.size(), t.method, ev, fi.ev,
                           fi.outside / t.volume, fi.uncovered / t.volume, fi.symdiff / t.volume,
                           fi.max_protrusion * 1e3, t.volume * 1e9, fi.error_estimate, b.seconds);
        }
      }
      sp.commit();
      written.push_back(summary);
    }
    return 0;
  });
}

} // namespace interlock::clumpgen
