#include "interlock/gridgen/cli.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/specimen_io.hpp"
#include "interlock/core/tool.hpp"
#include "interlock/core/version.hpp"
#include "interlock/core/vtk_writer.hpp"
#include "interlock/gridgen/checks.hpp"
#include "interlock/gridgen/generate.hpp"
#include "interlock/gridgen/render.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>
#include <map>

namespace interlock::gridgen {
namespace {

std::string describe(const ParamSpec& s) {
  std::string d = s.doc;
  if (s.kind == ParamKind::Real)
    d += " [" + (s.cli_unit.empty() ? std::string(si_unit(s.dim)) : s.cli_unit) + "]";
  return d + " (default " + s.default_text + ")";
}

} // namespace

int run_cli(int argc, char** argv) {
  ParamSet params;
  declare_grid_params(params);

  CLI::App app{"gridgen: bonded-sphere biaxial and triaxial geogrids.\n"
               "Lengths on the command line are in millimetres unless a unit is given "
               "(\"65 mm\", \"0.065 m\"); moduli in MPa. Files are SI.",
               "gridgen"};
  app.set_version_flag("--version", std::string(version()));
  std::string preset, params_file, out = "grid.h5", vtk, png, apertures;
  bool list = false, quiet = false, markdown = false;
  std::vector<std::string> sets;
  app.add_option("--preset", preset, "start from a preset grid of the seed papers (--list-presets)");
  app.add_flag("--list-presets", list, "list the presets and exit");
  app.add_option("--params", params_file, "TOML file of parameters (keys as the options below)");
  app.add_option("-o,--output", out, "specimen file (HDF5)")->capture_default_str();
  app.add_option("--vtk", vtk, "also write spheres and bonds as VTK PolyData (.vtp) for ParaView");
  app.add_option("--png", png, "also draw the grid (top and side views) as PNG");
  app.add_option("--apertures", apertures, "apertures as MDxCMD, e.g. 4x3");
  app.add_option("--set", sets, "KEY=VALUE for any parameter (repeatable)");
  app.add_flag("-q,--quiet", quiet, "no progress and no check table");
  app.add_flag("--params-markdown", markdown, "print the parameter table as Markdown and exit")
      ->group("");
  std::map<std::string, std::string> given;
  for (const auto& s : params.specs())
    app.add_option_function<std::string>(
           "--" + s.key, [&given, key = s.key](const std::string& v) { given[key] = v; },
           describe(s))
        ->group("Grid parameters");

  if (const int rc = parse_command_line(app, argc, argv, "gridgen"); rc >= 0)
    return rc;

  return run_guarded("gridgen", quiet, [&](std::vector<std::string>& written) {
    if (list) {
      for (const auto& p : presets())
        std::cout << fmt::format("{:<22} {}\n", p.name, p.description);
      return 0;
    }
    if (markdown) {
      std::cout << params.markdown();
      return 0;
    }
    const std::string cl = "command line";
    if (!preset.empty())
      apply_preset(params, preset);
    if (!params_file.empty())
      params.set_toml_file(params_file);
    if (!apertures.empty()) {
      const auto x = apertures.find('x');
      if (x == std::string::npos)
        fail(cl, "--apertures", apertures, "expected MDxCMD, e.g. 4x3");
      params.set("apertures-md", apertures.substr(0, x), cl + " --apertures");
      params.set("apertures-cmd", apertures.substr(x + 1), cl + " --apertures");
    }
    for (const auto& kv : sets) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos)
        fail(cl, "--set", kv, "expected KEY=VALUE");
      params.set(kv.substr(0, eq), kv.substr(eq + 1), cl);
    }
    for (const auto& [k, v] : given)
      params.set(k, v, cl + " --" + k);
    const GridSpec spec = grid_spec(params);

    // Fail on unwritable outputs before any work.
    check_writable(out, "--output");
    if (!vtk.empty())
      check_writable(vtk, "--vtk");
    if (!png.empty())
      check_writable(png, "--png");

    const auto t0 = std::chrono::steady_clock::now();
    if (!quiet)
      std::cerr << "gridgen: generating " << params.get_text("type") << " grid, "
                << spec.n_md << " x " << spec.n_cmd << " apertures\n";
    Specimen sp = generate(spec);
    const std::string cmd = command_line(argc, argv);
    sp.provenance = Provenance{"gridgen", version(), cmd,
                               "# preset: " + (preset.empty() ? "none" : preset) + "\n" +
                                   params.to_toml()};
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!quiet) {
      std::cerr << fmt::format("gridgen: {} spheres, {} bonds in {:.3f} s\n", sp.spheres.size(),
                               sp.bonds.size(), secs);
      std::cout << "checks:\n" << format_checks(sp.checks);
    }
    write_specimen(out, sp);
    written.push_back(out);
    if (!vtk.empty()) {
      write_vtp(vtk, specimen_polydata(sp));
      written.push_back(vtk);
    }
    if (!png.empty()) {
      render_png(sp, png);
      written.push_back(png);
    }
    return 0;
  });
}

} // namespace interlock::gridgen
