#include "interlock/postproc/output.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/plot.hpp"

#include <cstdio>
#include <fmt/format.h>
#include <fstream>

namespace interlock::postproc {

void write_csv(const std::string& path, const Table& t) {
  for (const auto& h : t.header)
    if (h.find(" [") == std::string::npos || h.back() != ']')
      throw Error("internal: table column '" + h + "' has no unit");
  AtomicPath out(path);
  {
    std::ofstream f(out.tmp());
    for (const auto& c : t.comments)
      f << "# " << c << "\n";
    for (size_t k = 0; k < t.header.size(); ++k)
      f << (k ? "," : "") << t.header[k];
    f << "\n";
    for (const auto& r : t.rows) {
      for (size_t k = 0; k < r.size(); ++k)
        f << (k ? "," : "") << fmt::format("{:.9g}", r[k]);
      f << "\n";
    }
  }
  out.commit();
}

void write_lines(const std::string& png, const Table& t, const std::vector<Curve>& curves,
                 const std::string& title, const std::string& style, const std::string& ylabel) {
  const std::string data = png + ".data.tmp";
  {
    std::ofstream f(data);
    for (const auto& r : t.rows) {
      for (size_t k = 0; k < r.size(); ++k)
        f << (k ? " " : "") << fmt::format("{:.9g}", r[k]);
      f << "\n";
    }
  }
  std::string plot = "plot ";
  for (size_t c = 0; c < curves.size(); ++c) {
    std::string using_y = std::to_string(curves[c].y + 1);
    if (!curves[c].filter.empty()) {
      const auto eq = curves[c].filter.find('=');
      using_y = fmt::format("(${} == {} ? ${} : 1/0)", std::stoi(curves[c].filter.substr(0, eq)) + 1,
                            curves[c].filter.substr(eq + 1), curves[c].y + 1);
    }
    plot += fmt::format("{}'{}' using {}:{} {}with {} title '{}'", c ? ", " : "", data, curves[c].x + 1,
                        using_y, curves[c].second_x ? "axes x2y1 " : "", style, curves[c].title);
  }
  std::string x2;
  for (const auto& c : curves)
    if (c.second_x)
      x2 = fmt::format("set x2label '{}'\nset x2tics\nset xtics nomirror\n", t.header[c.x]);
  const std::string script = fmt::format(
      "set terminal pngcairo size 1000,640 font 'sans,11' noenhanced\nset output '@OUT@'\nset title '{}'\n"
      "set xlabel '{}'\nset ylabel '{}'\nset grid\nset key outside right\n{}{}\n",
      title, t.header[curves[0].x], ylabel.empty() ? t.header[curves[0].y] : ylabel, x2, plot);
  render_with_data(script, png, data);
}

void render_with_data(const std::string& script, const std::string& png, const std::string& data) {
  try {
    render_gnuplot(script, png);
  } catch (...) {
    std::remove(data.c_str());
    throw;
  }
  std::remove(data.c_str());
}

} // namespace interlock::postproc
