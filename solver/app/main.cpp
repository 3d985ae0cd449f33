// solver SCENE.toml -o run.h5: parses the command line, runs the scene, maps errors to exit codes.
#include "interlock/core/error.hpp"
#include "interlock/core/tool.hpp"
#include "interlock/core/version.hpp"
#include "interlock/solver/runner.hpp"

#include <iostream>

int main(int argc, char** argv) {
  using namespace interlock;
  CLI::App app{"solver: DEM runs of the bodies gridgen and clumpgen make. The scene is TOML "
               "(docs/scene.md); run.h5 holds the time series and frames (docs/formats.md).",
               "solver"};
  app.set_version_flag("--version", std::string(version()));
  std::string scene_path;
  solver::RunOptions o;
  bool markdown = false;
  std::vector<std::string> overrides;
  app.add_option("scene", scene_path, "scene file (TOML)");
  app.add_option("-o,--output", o.output, "run file (HDF5)")->capture_default_str();
  app.add_option("--vtk", o.vtk_dir, "also write a ParaView series (frame_*.vtp, run.pvd) here");
  app.add_option("--set", overrides, "SECTION.KEY=VALUE: override a scene key (repeatable), e.g. "
                                     "--set protocol.normal_stress=50kPa --set run.threads=2");
  app.add_flag("--resume", o.resume, "continue a stopped run from its last checkpoint");
  std::string threads;
  app.add_option("--threads", threads, "OpenMP threads (overrides [run] threads); auto: the cores other processes "
                                       "leave free, measured again every 2 s (the results do not depend on it)")
      ->check(CLI::IsMember({"auto"}) | CLI::Range(1, 256));
  app.add_flag("-q,--quiet", o.quiet, "no progress");
  app.add_option("--stop-after", o.stop_after_steps, "stop after this many steps as if killed (tests)")
      ->group("");
  app.add_flag("--scene-markdown", markdown, "print the scene reference as Markdown and exit")->group("");
  if (const int rc = parse_command_line(app, argc, argv, "solver"); rc >= 0)
    return rc;
  return run_guarded("solver", o.quiet, [&](std::vector<std::string>&) {
    if (markdown) {
      std::cout << solver::scene_reference_markdown();
      return 0;
    }
    if (scene_path.empty())
      fail("command line", "no scene file (solver SCENE.toml -o run.h5; --help)");
    if (!threads.empty())
      o.threads = threads == "auto" ? -1 : std::stoi(threads); // checked above
    o.command_line = command_line(argc, argv);
    return solver::run_scene(solver::read_scene(scene_path, overrides), o);
  });
}
