#include "interlock/postproc/run_file.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/h5.hpp"
#include "interlock/core/run_io.hpp"
#include "interlock/core/specimen_io.hpp"

#include <cmath>
#include <sstream>

namespace interlock::postproc {
namespace {

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l))
    out.push_back(l);
  return out;
}

} // namespace

size_t Series::index(const std::string& name, const std::string& source) const {
  for (size_t c = 0; c < names.size(); ++c)
    if (names[c] == name || names[c].rfind(name + " [", 0) == 0)
      return c;
  std::string list;
  for (const auto& n : names)
    list += (list.empty() ? "" : ", ") + n;
  fail(source, "series", name, "no such series (the run has: " + list + ")");
}

std::vector<double> Series::column(const std::string& name, const std::string& source) const {
  const size_t c = index(name, source);
  std::vector<double> out(rows());
  for (size_t r = 0; r < rows(); ++r)
    out[r] = values[r * names.size() + c];
  return out;
}

const std::string& Series::full_name(const std::string& name, const std::string& source) const {
  return names[index(name, source)];
}

RunFile::RunFile(const std::string& path) : path_(path) {
  const H5File f = H5File::open(path);
  read_provenance(f, "interlock.run");
  frame_names_ = run_frame_groups(f);
}

double RunFile::frame_time(size_t k) const {
  const H5File f = H5File::open(path_);
  return f.attr_number(frame_names_.at(k), "time");
}

size_t RunFile::frame_at(double t) const {
  if (frame_names_.empty())
    fail(path_, "the run has no frames");
  size_t best = 0;
  double bd = 1e300;
  for (size_t k = 0; k < frame_names_.size(); ++k) {
    const double d = std::abs(frame_time(k) - t);
    if (d < bd) {
      bd = d;
      best = k;
    }
  }
  return best;
}

Frame RunFile::frame(size_t k) const {
  if (k >= frame_names_.size())
    fail(path_, "frame", std::to_string(k),
         "no such frame (the run has " + std::to_string(frame_names_.size()) + ")");
  return read_run_frame(H5File::open(path_), frame_names_[k]);
}

std::vector<std::pair<std::string, double>> RunFile::report() const {
  const H5File f = H5File::open(path_);
  std::vector<std::pair<std::string, double>> r;
  if (!f.exists("/report"))
    return r;
  const auto names = lines_of(f.attr_text("/report", "names"));
  const auto values = f.exists("/report/values") ? f.read_f64("/report/values") : std::vector<double>{};
  if (names.size() != values.size() && !(values.empty() && names.size() == 1 && names[0].empty()))
    fail(path_, "/report: names and values disagree");
  for (size_t k = 0; k < values.size(); ++k)
    r.emplace_back(names[k], values[k]);
  return r;
}

Series RunFile::series() const {
  const H5File f = H5File::open(path_);
  Series s;
  if (!f.exists("/series"))
    fail(path_, "missing group /series");
  s.names = lines_of(f.attr_text("/series", "names"));
  if (f.has_attr("/series", "stages"))
    s.stages = lines_of(f.attr_text("/series", "stages"));
  size_t cols = 0;
  s.values = f.read_f64("/series/values", &cols);
  if (!s.values.empty() && cols != s.names.size())
    fail(path_, "/series: names and columns disagree");
  return s;
}

std::vector<std::string> RunFile::material_names() const {
  const H5File f = H5File::open(path_);
  return lines_of(f.attr_text("/materials", "names"));
}

std::vector<GridTags> RunFile::grids() const {
  const H5File f = H5File::open(path_);
  std::vector<GridTags> out;
  if (!f.exists("/grids"))
    return out;
  for (const auto& name : lines_of(f.attr_text("/grids", "names"))) {
    const std::string p = "/grids/" + name;
    GridTags g;
    g.name = name;
    g.first_id = static_cast<int>(f.attr_number(p, "first_id"));
    g.tags = read_tag_table(f, p + "/tags");
    std::vector<Junction> js;
    read_element_tables(f, p + "/elements", js, g.ribs);
    for (const auto& j : js)
      g.junction_centre.push_back(j.centre);
    out.push_back(std::move(g));
  }
  return out;
}

GridTags RunFile::grid(const std::string& name) const {
  auto all = grids();
  if (all.empty())
    fail(path_, "the run carries no grid tags (no [grid] in its scene): this analysis needs them");
  if (name.empty()) {
    if (all.size() > 1)
      fail(path_, "--grid", "", "the run has several grids: name one");
    return all[0];
  }
  for (auto& g : all)
    if (g.name == name)
      return g;
  fail(path_, "--grid", name, "no such grid in the run");
}

void write_run_file(const std::string& path, const std::vector<Frame>& frames, const Series& s,
                    const std::vector<GridTags>& grids, const std::vector<std::string>& materials) {
  AtomicPath out(path);
  {
    H5File f = H5File::create(out.tmp());
    write_provenance(f, "interlock.run", Provenance{"synthetic", "0", "write_run_file", ""});
    std::string m;
    for (const auto& x : materials)
      m += (m.empty() ? "" : "\n") + x;
    f.group("/materials");
    f.attr("/materials", "names", m);
    f.group("/series");
    std::string names;
    for (const auto& n : s.names)
      names += (names.empty() ? "" : "\n") + n;
    f.attr("/series", "names", names);
    if (!s.stages.empty()) {
      std::string stages;
      for (const auto& n : s.stages)
        stages += (stages.empty() ? "" : "\n") + n;
      f.attr("/series", "stages", stages);
    }
    f.write("/series/values", s.values, std::max<size_t>(1, s.names.size()));
    for (size_t k = 0; k < frames.size(); ++k)
      write_run_frame(f, static_cast<long>(k), frames[k]);
    for (const auto& g : grids) {
      std::vector<Junction> js;
      for (const auto& c : g.junction_centre)
        js.push_back(Junction{c});
      write_grid_tags(f, g.name, g.first_id, g.tags, js, g.ribs);
    }
  }
  out.commit();
}

} // namespace interlock::postproc
