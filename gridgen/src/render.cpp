#include "interlock/gridgen/render.hpp"

#include "interlock/core/error.hpp"
#include "interlock/core/plot.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <unistd.h>

namespace interlock::gridgen {
namespace {

int colour_index(const SphereTags& t) {
  if (t.clamp)
    return 5;
  if (t.kind == ElementKind::Junction)
    return 0;
  return static_cast<int>(t.family); // 1 MD, 2 CMD, 3 diagA, 4 diagB
}

} // namespace

void render_png(const Specimen& s, const std::string& path) {
  if (s.spheres.size() == 0)
    fail(path, "nothing to draw: the specimen has no spheres");
  const std::string data = path + ".tmp" + std::to_string(::getpid()) + ".dat";
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, zmax = 0;
  {
    std::ofstream f(data);
    if (!f)
      fail(path, "cannot write plot data beside the figure");
    for (size_t i = 0; i < s.spheres.size(); ++i) {
      const auto& p = s.spheres.pos[i];
      const double r = s.spheres.radius[i];
      f << fmt::format("{:.6g} {:.6g} {:.6g} {:.6g} {}\n", p[0] * 1e3, p[1] * 1e3, p[2] * 1e3,
                       r * 1e3, colour_index(s.spheres.tag[i]));
      x0 = std::min(x0, p[0] - r);
      x1 = std::max(x1, p[0] + r);
      y0 = std::min(y0, p[1] - r);
      y1 = std::max(y1, p[1] + r);
      zmax = std::max(zmax, std::abs(p[2]) + r);
    }
  }
  // Side view window: the first two pitches in x (to show thickness at a readable scale).
  double pitch = 0;
  for (const auto& r : s.ribs)
    if (r.junction_a >= 0) {
      pitch = std::hypot(r.end[0] - r.start[0], r.end[1] - r.start[1]);
      break;
    }
  const double xs0 = x0 * 1e3, xs1 = std::min(x1, x0 + 2.2 * pitch) * 1e3;
  const double W = (x1 - x0) * 1e3, H = (y1 - y0) * 1e3;
  const int width = 1400;
  const int top_h = std::clamp(static_cast<int>(width * H / W), 300, 1800);
  const int side_h = 260;
  const std::string script = fmt::format(
      R"(set terminal pngcairo size {w},{h} font "sans,11"
set output '@OUT@'
set palette defined (0 '#808080', 1 '#d62728', 2 '#1f77b4', 3 '#2ca02c', 4 '#ff7f0e', 5 '#333333')
set cbrange [0:5]
unset colorbox
set style fill solid 0.85 noborder
set multiplot
set size 1,{ft:.4f}
set origin 0,{fs:.4f}
set title "top view (x = MD, y = CMD), mm; grey junction, red MD, blue CMD, green/orange diagonal, black clamp"
set size ratio -1
set xrange [{x0}:{x1}]
set yrange [{y0}:{y1}]
plot '{d}' using 1:2:4:5 with circles lc palette notitle
set size 1,{fs:.4f}
set origin 0,0
set title "side view (x-z, first two pitches), mm"
set size ratio -1
set xrange [{xs0}:{xs1}]
set yrange [{zm0}:{zm1}]
plot '{d}' using 1:3:4:5 with circles lc palette notitle
unset multiplot
)",
      fmt::arg("w", width), fmt::arg("h", top_h + side_h),
      fmt::arg("ft", static_cast<double>(top_h) / (top_h + side_h)),
      fmt::arg("fs", static_cast<double>(side_h) / (top_h + side_h)), fmt::arg("x0", x0 * 1e3),
      fmt::arg("x1", x1 * 1e3), fmt::arg("y0", y0 * 1e3), fmt::arg("y1", y1 * 1e3),
      fmt::arg("d", data), fmt::arg("xs0", xs0), fmt::arg("xs1", xs1),
      fmt::arg("zm0", -zmax * 1e3 * 1.5), fmt::arg("zm1", zmax * 1e3 * 1.5));
  try {
    render_gnuplot(script, path);
  } catch (...) {
    std::remove(data.c_str());
    throw;
  }
  std::remove(data.c_str());
}

} // namespace interlock::gridgen
