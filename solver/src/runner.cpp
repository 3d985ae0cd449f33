#include "interlock/solver/runner.hpp"
#include "interlock/solver/thread_share.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/h5.hpp"
#include "interlock/core/run_io.hpp"
#include "interlock/core/specimen_io.hpp"
#include "interlock/core/version.hpp"
#include "interlock/core/vtk_writer.hpp"
#include "interlock/solver/checkpoint.hpp"
#include "interlock/solver/prepared_state.hpp"
#include "interlock/solver/setup.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <optional>

namespace interlock::solver {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> series_names(const Setup& st) {
  std::vector<std::string> n = {"time [s]", "stage [-]", "kinetic_energy [J]", "unbalanced_force_ratio [-]",
                                "contacts [-]", "bonds_broken [-]"};
  for (const auto& w : st.engine.walls)
    for (const char* q : {"fx [N]", "fy [N]", "fz [N]", "x [m]", "y [m]", "z [m]", "normal_stress [Pa]"})
      n.push_back("wall." + w.name + "." + q);
  for (const auto& g : st.grids)
    for (const char* q : {"clamp_fx [N]", "clamp_fy [N]", "clamp_fz [N]", "clamp_dx [m]"})
      n.push_back("grid." + g.name + "." + q);
  n.insert(n.end(), st.extra_series.begin(), st.extra_series.end());
  return n;
}

std::vector<double> series_row(const Setup& st, int stage) {
  const Engine& e = st.engine;
  std::vector<double> r = {e.time, static_cast<double>(stage), e.kinetic_energy(), e.unbalanced_force_ratio()};
  r.push_back(static_cast<double>(e.sphere_contacts()));
  r.push_back(e.bonds_broken);
  for (const auto& w : e.walls) {
    const double area = w.servo ? w.servo_area : (w.finite() ? 4 * w.half_u * w.half_v : 0);
    r.insert(r.end(), {w.force.x, w.force.y, w.force.z, w.point.x, w.point.y, w.point.z,
                       area > 0 ? -dot(w.force, w.normal) / area : 0.0});
  }
  for (size_t g = 0; g < st.grids.size(); ++g) {
    V4 f{};
    double dx = 0;
    int nc = 0;
    const auto& gr = st.grids[g];
    for (size_t k = 0; gr.first_id >= 0 && k < gr.spec.spheres.size(); ++k)
      if (gr.spec.spheres.tag[k].clamp) {
        const int i = e.p.index_of[gr.first_id + static_cast<int>(k)];
        sub(f, e.p.force[i]); // the clamp holds the spheres: its force is minus theirs
        dx += e.p.pos[i].x - (gr.spec.spheres.pos[k][0] + gr.offset.x);
        ++nc;
      }
    r.insert(r.end(), {f.x, f.y, f.z, nc ? dx / nc : 0.0});
  }
  if (st.extra_row)
    st.extra_row(st, r);
  return r;
}

void write_series(H5File& f, const RunProgress& rp) {
  f.remove("/series");
  f.group("/series");
  std::string names;
  for (const auto& s : rp.series_names)
    names += (names.empty() ? "" : "\n") + s;
  f.attr("/series", "names", names);
  f.write("/series/values", rp.series, rp.series_names.size());
}

RunFrame make_frame(const Engine& e) {
  RunFrame fr;
  fr.time = e.time;
  fr.step = static_cast<double>(e.steps);
  auto v = [](const V4& q) { return Vec3{q.x, q.y, q.z}; };
  for (size_t k = 0; k < e.p.size(); ++k) { // spheres in stable-id order
    const int i = e.p.index_of[k];
    fr.pos.push_back(v(e.p.pos[i]));
    fr.vel.push_back(v(e.p.vel[i]));
    fr.omega.push_back(v(e.p.omega[i]));
    fr.rot.push_back(v(e.p.rot[i]));
    fr.radius.push_back(e.p.pos[i].w);
    fr.material.push_back(e.p.material[i]);
    fr.body.push_back(e.p.body[i]);
    fr.flags.push_back(static_cast<std::int8_t>(e.p.flags[i]));
  }
  const ContactSnapshot c = contact_snapshot(e.p, e.nl, e.walls, e.table);
  for (size_t k = 0; k < c.kind.size(); ++k) {
    fr.cids.push_back({c.ids[2 * k], c.ids[2 * k + 1]});
    fr.ckind.push_back(c.kind[k]);
    fr.cpoint.push_back({c.point[3 * k], c.point[3 * k + 1], c.point[3 * k + 2]});
    fr.cnormal.push_back({c.normal[3 * k], c.normal[3 * k + 1], c.normal[3 * k + 2]});
    fr.cfn.push_back(c.fn[k]);
    fr.cfs.push_back({c.fs[3 * k], c.fs[3 * k + 1], c.fs[3 * k + 2]});
  }
  for (const auto& b : e.bonds()) {
    fr.bids.push_back({b.a, b.b});
    fr.bclass.push_back(b.cls);
    fr.bbroken.push_back(b.broken ? 1 : 0);
    fr.bstrain.push_back(b.strain());
    fr.bfn.push_back(b.fn);
    fr.bfs.push_back(v(b.fs));
    fr.bmt.push_back(b.mt);
    fr.bmb.push_back(v(b.mb));
  }
  for (const auto& w : e.walls) {
    fr.wpoint.push_back(v(w.point));
    fr.wforce.push_back(v(w.force));
  }
  return fr;
}

// The VTK frame k of a run's `--vtk` folder (the .pvd lists them by these names).
std::string vtk_frame_name(long k) { return fmt::format("frame_{:06d}.vtp", k); }

void write_vtk_frame(const std::string& dir, const Engine& e, long index) {
  PolyData d;
  PointField radius{"radius", {}, 1}, id{"id", {}, 1}, vel{"velocity", {}, 3}, mat{"material", {}, 1};
  for (size_t k = 0; k < e.p.size(); ++k) {
    const int i = e.p.index_of[k];
    d.points.push_back({e.p.pos[i].x, e.p.pos[i].y, e.p.pos[i].z});
    radius.values.push_back(e.p.pos[i].w);
    id.values.push_back(static_cast<double>(k));
    vel.values.insert(vel.values.end(), {e.p.vel[i].x, e.p.vel[i].y, e.p.vel[i].z});
    mat.values.push_back(e.p.material[i]);
  }
  d.point_fields = {radius, id, vel, mat};
  PointField strain{"bond_strain", {}, 1}, force{"bond_fn", {}, 1};
  for (const auto& b : e.bonds()) {
    if (b.broken)
      continue;
    d.lines.push_back({b.a, b.b});
    strain.values.push_back(b.strain());
    force.values.push_back(b.fn);
  }
  d.line_fields = {strain, force};
  write_vtp((fs::path(dir) / vtk_frame_name(index)).string(), d);
}

void write_pvd(const std::string& dir, const std::vector<double>& times) {
  std::ofstream f(fs::path(dir) / "run.pvd");
  f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (size_t k = 0; k < times.size(); ++k)
    f << fmt::format("<DataSet timestep=\"{:.9g}\" file=\"{}\"/>\n", times[k], vtk_frame_name(static_cast<long>(k)));
  f << "</Collection>\n</VTKFile>\n";
}

void write_static(H5File& f, const Setup& st, const Scene& sc, const std::string& cmd) {
  write_provenance(f, "interlock.run", Provenance{"solver", version(), cmd, sc.text});
  std::string mats;
  for (const auto& m : st.materials)
    mats += (mats.empty() ? "" : "\n") + m;
  f.group("/materials");
  f.attr("/materials", "names", mats);
  f.attr("/", "density_scaling", st.density_scaling);
  f.attr("/", "protocol", st.protocol);
}

// What is known only at the end: the grids' places in the run, the stages' figures.
void write_final(H5File& f, const Setup& st) {
  f.attr("/", "dt", st.engine.dt);
  std::string stages; // the names behind the series' stage numbers
  for (const auto& sg : st.stages)
    stages += (stages.empty() ? "" : "\n") + sg.name;
  f.attr("/series", "stages", stages);
  for (const auto& g : st.grids) {
    if (g.first_id < 0)
      continue;
    // The specimen's tags travel with the run: sphere k of the grid is run id first_id + k.
    write_grid_tags(f, g.name, g.first_id, g.spec.spheres.tag, g.spec.junctions, g.spec.ribs);
    f.attr("/grids/" + g.name, "source", g.file);
    f.attr("/grids/" + g.name, "source_command_line", g.spec.provenance.command_line);
  }
  f.remove("/report");
  f.group("/report");
  std::string names;
  std::vector<double> values;
  for (const auto& [k, v] : st.report) {
    names += (names.empty() ? "" : "\n") + k;
    values.push_back(v);
  }
  f.attr("/report", "names", names);
  if (!values.empty())
    f.write("/report/values", values, 1);
}

// Re-derives what the setup keeps outside the engine after a checkpoint is read.
void after_resume(Setup& st) {
  for (auto& g : st.grids) {
    const double id = report_get(st.report, "grid." + g.name + ".first_id [-]");
    if (std::isfinite(id)) {
      g.first_id = static_cast<int>(id);
      g.offset = {report_get(st.report, "grid." + g.name + ".offset_x [m]"),
                  report_get(st.report, "grid." + g.name + ".offset_y [m]"),
                  report_get(st.report, "grid." + g.name + ".offset_z [m]"), 0};
    }
  }
}

} // namespace

int run_scene(const Scene& sc, const RunOptions& o) {
  check_writable(o.output, "--output");
  const std::string partial = o.output + ".partial", ckpt = o.output + ".checkpoint";
  Setup st = build_setup(sc);
  Engine& e = st.engine;
  if (o.threads != 0)
    e.threads = o.threads;
  const bool share = e.threads <= 0; // --threads auto or [run] threads = 0
  ThreadShare sharing;
  if (share)
    e.threads = sharing.threads();
  const int save_after = save_state_stage(st, sc);
  const std::string state_out = sc.run.get_text("save_state");
  if (save_after >= 0)
    check_writable(state_out, "[run] save_state");
  RunProgress rp;
  rp.series_names = series_names(st);
  if (!o.resume && !sc.run.get_text("start_from").empty()) {
    const int threads = e.threads;
    start_from_state(st, sc, rp);
    after_resume(st);
    e.threads = threads;
  }
  // A run that ends in an error (a stage's check, a diverged step) leaves no partial file: it
  // would end the same way when resumed. Its VTK frames go too (and their folder, if that is
  // then empty). A killed run keeps them all (and its checkpoint), and so does a resume refused
  // before it starts (another scene, say).
  struct Discard {
    std::string partial, ckpt, vtk;
    const long& frames;
    bool armed = false;
    ~Discard() {
      if (!armed)
        return;
      std::error_code ec;
      fs::remove(partial, ec);
      fs::remove(ckpt, ec);
      if (vtk.empty())
        return;
      for (long k = 0; k < frames; ++k)
        fs::remove(fs::path(vtk) / vtk_frame_name(k), ec);
      if (fs::is_directory(vtk, ec) && fs::is_empty(vtk, ec))
        fs::remove(vtk, ec);
    }
  } discard{partial, ckpt, o.vtk_dir, rp.frames};
  if (o.resume) {
    if (!fs::exists(partial))
      fail(partial, "nothing to resume: no partial run file");
    load_checkpoint(ckpt, e, rp, sc.text);
    st.report = rp.report;
    after_resume(st);
    discard.armed = true; // restored: from here on it is the run's own error
    if (o.threads > 0)
      e.threads = o.threads;
    if (share)
      e.threads = sharing.threads();
  } else {
    std::remove(ckpt.c_str());
    discard.armed = true;
    H5File f = H5File::create(partial);
    write_static(f, st, sc, o.command_line);
  }
  if (!o.vtk_dir.empty())
    fs::create_directories(o.vtk_dir);
  const double eps = 1e-9;
  std::optional<H5File> file;
  file.emplace(H5File::open_rw(partial));
  H5File& f = *file;
  // A resumed run rewrites whatever was written after its checkpoint: every frame from the
  // checkpoint's count on, whether or not the numbering has gaps.
  for (const auto& g : run_frame_groups(f))
    if (std::stol(g.substr(g.rfind('/') + 1)) >= rp.frames)
      f.remove(g);
  f.flush();
  // With checkpoints the run file is written only at them (the frames since the last one, the
  // series) and flushed before the checkpoint is: a killed run's file is then the one its
  // checkpoint describes, not one whose library buffers died with it.
  std::vector<std::pair<long, RunFrame>> pending;
  auto write_pending = [&] {
    for (const auto& [k, fr] : pending)
      write_run_frame(f, k, fr);
    pending.clear();
  };
  auto frame = [&] {
    pending.emplace_back(rp.frames, make_frame(e));
    if (st.checkpoint_dt <= 0)
      write_pending();
    if (!o.vtk_dir.empty())
      write_vtk_frame(o.vtk_dir, e, rp.frames);
    ++rp.frames;
    rp.frame_times.push_back(e.time);
  };
  auto row = [&] {
    const auto r = series_row(st, rp.stage);
    rp.series.insert(rp.series.end(), r.begin(), r.end());
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  const long first_step = rp.step;
  const int nstages = static_cast<int>(st.stages.size());
  while (rp.stage < nstages) {
    Stage& s = st.stages[rp.stage];
    if (!rp.stage_entered) {
      if (s.enter)
        s.enter(st);
      rp.stage_t0 = e.time;
      rp.stage_entered = true;
      rp.in_stage = 0;
      if (s.frame_interval > 0)
        rp.next_frame = e.time; // its frames counted from its start
      if (rp.step == 0 && rp.frames == 0)
        frame();
      if (!o.quiet && nstages > 1)
        std::cerr << fmt::format("solver: stage {}/{} '{}' ({} spheres, dt {:.3g} s, up to {:.4g} s)\n",
                                 rp.stage + 1, nstages, s.name, e.p.size(), e.dt, s.max_duration);
    }
    for (;;) {
      const double t = e.time - rp.stage_t0;
      if (t >= s.max_duration - eps * e.dt && !(s.extend && t < s.extend_to - eps * e.dt && s.extend(st)))
        break;
      if (s.done && t >= s.min_duration && ++rp.in_stage % 50 == 0 && s.done(st))
        break;
      if (s.control)
        s.control(st, t);
      e.step();
      ++rp.step;
      if (st.series_dt > 0 ? e.time >= rp.next_series - eps * e.dt : rp.step % 100 == 0) {
        row();
        rp.next_series = e.time + st.series_dt;
      }
      const double frame_dt = s.frame_interval > 0 ? s.frame_interval : st.frame_dt;
      if (frame_dt > 0 && e.time >= rp.next_frame + frame_dt - eps * e.dt) {
        frame();
        rp.next_frame = e.time;
      }
      if (st.checkpoint_dt > 0 && e.time >= rp.next_checkpoint + st.checkpoint_dt - eps * e.dt) {
        rp.next_checkpoint = e.time;
        write_pending();
        write_series(f, rp);
        f.flush();
        rp.report = st.report;
        save_checkpoint(ckpt, e, rp, sc.text);
      }
      const auto now = std::chrono::steady_clock::now();
      if (share)
        e.threads = sharing.update(now);
      if (!o.quiet && std::chrono::duration<double>(now - last).count() > 2.0) {
        last = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double rate = (rp.step - first_step) / el, ts = e.time - rp.stage_t0;
        const double limit = s.extend && ts > s.max_duration ? s.extend_to : s.max_duration; // extended
        std::cerr << fmt::format("solver: {}step {}, t = {:.4g} s ({:.4g} of up to {:.4g} s in '{}'), "
                                 "{:.0f} steps/s, stage ETA {:.0f} s, unbalanced force ratio {:.3g}, threads {}\n",
                                 nstages > 1 ? fmt::format("stage {}/{}, ", rp.stage + 1, nstages) : "",
                                 rp.step, e.time, ts, limit, s.name, rate, (limit - ts) / e.dt / rate, e.unbalanced_force_ratio(), e.threads);
      }
      if (o.stop_after_steps >= 0 && rp.step - first_step >= o.stop_after_steps)
        std::_Exit(3); // as if killed: nothing closed or flushed, the partial file and the checkpoint stay
    }
    if (s.leave)
      s.leave(st);
    if (!o.quiet && nstages > 1) {
      std::string figs;
      for (const auto& [k, v] : st.report)
        if (k.rfind(s.name + ".", 0) == 0)
          figs += fmt::format(" {} = {:.4g};", k.substr(s.name.size() + 1), v);
        else if (s.name == "normal.load" && k.rfind("specimen.", 0) == 0)
          figs += fmt::format(" {} = {:.4g};", k, v);
      std::cerr << fmt::format("solver: stage '{}' ended at t = {:.4g} s:{}\n", s.name, e.time, figs);
    }
    row();
    frame(); // every stage ends with a frame
    ++rp.stage;
    rp.stage_entered = false;
    if (rp.stage - 1 == save_after) {
      rp.report = st.report;
      save_state(state_out, e, rp, preparation_identity(st, sc, save_after));
      if (!o.quiet)
        std::cerr << fmt::format("solver: state after '{}' written to {}\n", s.name, state_out);
      break;
    }
  }
  write_pending();
  write_series(f, rp);
  write_final(f, st);
  file.reset();
  if (!o.vtk_dir.empty())
    write_pvd(o.vtk_dir, rp.frame_times);
  fs::rename(partial, o.output);
  std::remove(ckpt.c_str());
  discard.armed = false;
  if (!o.quiet)
    std::cerr << fmt::format("solver: {} steps, {} stages, {} frames, wrote {}\n", rp.step, nstages,
                             rp.frames, o.output);
  return 0;
}

} // namespace interlock::solver
