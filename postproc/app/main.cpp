// postproc ANALYSIS run.h5 [options]: thin main over the analyses registry.
#include "interlock/core/error.hpp"
#include "interlock/core/tool.hpp"
#include "interlock/core/units.hpp"
#include "interlock/core/version.hpp"
#include "interlock/postproc/analyses.hpp"
#include "interlock/postproc/diagnose/diagnose.hpp"

#include <iostream>
#include <tuple>

int main(int argc, char** argv) {
  using namespace interlock;
  using namespace interlock::postproc;
  CLI::App app{"postproc: what the papers measure, from a run file. Tables (CSV, units in the "
               "headers) and figures (PNG) go to --output (a folder).",
               "postproc"};
  app.set_version_flag("--version", std::string(version()));
  app.require_subcommand(1);
  Options o;
  std::string run_path, slice = "5 mm", section_y = "0 m", section_half = "10 mm", zlo, zhi,
                        grid_z, d50, height_bin = "10 mm", voxel, xlo, xhi, ylo, yhi, cyl;
  for (const auto& a : analyses()) {
    auto* s = app.add_subcommand(a.name, a.doc);
    s->add_option("run", run_path, "run file (run.h5)")->required();
    s->add_option("-o,--output", o.out_dir, "output folder")->capture_default_str();
    s->add_option("--frame", o.frame, "frame index (default: the last)");
    s->add_option("--time", o.time, "the frame nearest this time, s");
    s->add_flag("-q,--quiet", o.quiet, "print nothing but errors");
    const std::string n = a.name;
    if (n == "rib-strain" || n == "junction-strain" || n == "rib-rotation" || n == "resistance")
      s->add_option("--grid", o.grid, "grid name (default: the only one)");
    if (n == "rib-strain" || n == "junction-strain")
      s->add_option("--family", o.family, "rib family: MD, CMD, diagA, diagB")->capture_default_str();
    if (n == "roses") {
      s->add_option("--plane", o.plane, "projection plane: xz, xy, yz")->capture_default_str();
      s->add_option("--bin", o.bin_deg, "bin width, degrees (divides 360)")->capture_default_str();
      s->add_option("--contacts", o.contacts, "all, aggregate, grid, wall")->capture_default_str();
      s->add_option("--z-lo", zlo, "region: lowest contact height (\"80 mm\")");
      s->add_option("--z-hi", zhi, "region: highest contact height");
    }
    if (n == "shear-band") {
      s->add_option("--slice", slice, "slice thickness")->capture_default_str();
      s->add_option("--threshold", o.threshold, "curvature threshold, 1/unit")->capture_default_str();
      s->add_option("--unit", o.unit, "length unit of profile and curvature: mm or m")->capture_default_str();
      s->add_option("--grid-z", grid_z, "grid level (default: mean height of the grid spheres)");
      s->add_option("--d50", d50, "D50 for thickness in D50 (default: mean sphere diameter)");
    }
    if (n == "porosity") {
      s->add_option("--slice", slice, "slice thickness")->capture_default_str();
      s->add_option("--voxel", voxel, "spacing of the points tested (default: the smallest aggregate radius / 8, or coarser to keep to 2e8 points)");
      for (auto [flag, var, what] : {std::tuple{"--x-lo", &xlo, "lowest x"}, {"--x-hi", &xhi, "highest x"},
                                     {"--y-lo", &ylo, "lowest y"}, {"--y-hi", &yhi, "highest y"},
                                     {"--z-lo", &zlo, "lowest z"}, {"--z-hi", &zhi, "highest z"}})
        s->add_option(flag, *var, std::string("region: ") + what + " (default: the aggregate's extent)");
      s->add_option("--radius", cyl, "region: the cylinder of this radius about the region's centre line (a triaxial specimen)");
    }
    if (n == "resistance") {
      s->add_option("--alpha-c", o.alpha_c_deg, "critical angle, degrees")->capture_default_str();
      s->add_option("--clamp-series", o.clamp_series, "series of the clamp force on the grid along x");
      s->add_option("--total-series", o.total_series, "series of the total shear force")->required();
    }
    if (n == "fields") {
      s->add_option("--field", o.field, "section, wall or plate")->capture_default_str();
      s->add_option("--section-y", section_y, "section plane y")->capture_default_str();
      s->add_option("--half", section_half, "section half-thickness")->capture_default_str();
      s->add_option("--wall", o.wall, "wall index (order of the scene's wall names)");
      s->add_option("--height-bin", height_bin, "height bins of the wall force")->capture_default_str();
      s->add_option("--plate-body", o.plate_body, "clump index of the plate");
    }
    if (n == "curves") {
      s->add_option("--x", o.x_series, "series on the x axis")->required();
      s->add_option("--y", o.y_series, "series on the y axis")->required();
      s->add_option("--stage", o.stage, "only the rows of this stage of a protocol run (e.g. shear, pull)");
    } else if (n != "report") {
      s->add_option("--stage", o.stage,
                    "a protocol run's stage (e.g. shear, pull): measured from the frame that opens it to the one that closes it");
    }
  }
  diagnose::DiagnoseOptions dx;
  {
    auto* s = app.add_subcommand("diagnose", "calibrate a scene to measured curves, find where they disagree, name the "
                                             "missing effect, refit, report before and after (docs/diagnose.md)");
    s->add_option("--scene", dx.scene, "the model's scene (TOML)")->required();
    s->add_option("--measured", dx.measured, "measured curve, CSV (docs/formats.md); repeatable")->required();
    s->add_option("--holdout", dx.holdout, "held-out curve: not fitted, predicted; repeatable");
    s->add_option("--fit", dx.fit, "the model's own parameter: SECTION.KEY=LO:HI[:START]; repeatable")->required();
    s->add_option("--x", dx.x_series, "run.h5 series of the curves' x")->capture_default_str();
    s->add_option("--y", dx.y_series, "run.h5 series of the curves' y")->capture_default_str();
    s->add_option("--candidates", dx.candidates, "only these effects (default: the whole library)");
    s->add_option("--set", dx.sets, "SECTION.KEY=VALUE for every model run; repeatable");
    s->add_option("--solver", dx.solver, "solver executable (default: the one next to postproc)");
    s->add_option("--jobs", dx.jobs, "solver runs at a time")->capture_default_str()->check(CLI::Range(1, 64));
    s->add_option("--permutations", dx.perms, "permutations of the residual scan")->capture_default_str()->check(CLI::Range(99, 100000));
    s->add_option("--alpha", dx.alpha, "family-wise level of the localisation")->capture_default_str()->check(CLI::Range(1e-6, 0.5));
    s->add_option("--top", dx.top, "candidates refitted")->capture_default_str()->check(CLI::Range(1, 20));
    s->add_option("--max-evals", dx.max_evals, "model runs per fit")->capture_default_str()->check(CLI::Range(5, 10000));
    s->add_option("--packings", dx.packings.count, "packing seeds the model is averaged over (granular scenes; their spread joins the noise)")
        ->capture_default_str()->check(CLI::Range(1, 64));
    s->add_option("--first-seed", dx.packings.first_seed, "the first packing seed")->capture_default_str();
    s->add_option("--seed-key", dx.packings.seed_key, "the scene key of the packing seed")->capture_default_str();
    s->add_option("--prepare-after", dx.packings.prepare_after,
                  "prepare each packing once per test condition up to this stage (e.g. normal.load) and start every model run from it");
    s->add_option("--states", dx.packings.states_dir, "keep the prepared packings in this folder and reuse them in later diagnoses");
    s->add_flag("--no-plots", [&](std::int64_t) { dx.plots = false; }, "CSV and report only");
    s->add_option("-o,--output", dx.out_dir, "output folder")->capture_default_str();
    s->add_flag("-q,--quiet", dx.quiet, "print nothing but errors");
  }
  if (const int rc = parse_command_line(app, argc, argv, "postproc"); rc >= 0)
    return rc;
  if (app.got_subcommand("diagnose"))
    return run_guarded("postproc", dx.quiet, [&](std::vector<std::string>& written) {
      diagnose::run_diagnose(dx, written);
      return 0;
    });
  return run_guarded("postproc", o.quiet, [&](std::vector<std::string>& written) {
    const std::string cl = "command line";
    o.slice = parse_quantity(slice, Dim::Length, "m", cl + " --slice");
    o.section_y = parse_quantity(section_y, Dim::Length, "m", cl + " --section-y");
    o.section_half = parse_quantity(section_half, Dim::Length, "m", cl + " --half");
    o.height_bin = parse_quantity(height_bin, Dim::Length, "m", cl + " --height-bin");
    for (auto [text, var, flag] : {std::tuple{&xlo, &o.x_lo, "--x-lo"}, {&xhi, &o.x_hi, "--x-hi"},
                                   {&ylo, &o.y_lo, "--y-lo"}, {&yhi, &o.y_hi, "--y-hi"},
                                   {&voxel, &o.voxel, "--voxel"}, {&cyl, &o.cyl_radius, "--radius"}})
      if (!text->empty())
        *var = parse_quantity(*text, Dim::Length, "m", cl + " " + flag);
    if (!zlo.empty())
      o.z_lo = parse_quantity(zlo, Dim::Length, "m", cl + " --z-lo");
    if (!zhi.empty())
      o.z_hi = parse_quantity(zhi, Dim::Length, "m", cl + " --z-hi");
    if (!grid_z.empty())
      o.grid_z = parse_quantity(grid_z, Dim::Length, "m", cl + " --grid-z");
    if (!d50.empty())
      o.d50 = parse_quantity(d50, Dim::Length, "mm", cl + " --d50");
    for (const auto& a : analyses())
      if (app.got_subcommand(a.name)) {
        const RunFile run(run_path);
        a.run(run, o, written);
      }
    return 0;
  });
}
