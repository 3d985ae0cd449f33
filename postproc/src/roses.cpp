#include "interlock/postproc/roses.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"
#include "interlock/core/plot.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>

namespace interlock::postproc {
namespace {
constexpr double kPi = 3.14159265358979323846;

std::array<int, 2> axes(const std::string& plane) {
  if (plane == "xz")
    return {0, 2};
  if (plane == "xy")
    return {0, 1};
  if (plane == "yz")
    return {1, 2};
  fail("command line", "--plane", plane, "not one of: xz, xy, yz");
}
} // namespace

RoseFit fit_roses(const RoseInput& in, const std::string& plane, double bin_deg) {
  if (in.normal.empty())
    fail("roses", "no contacts after the filters: nothing to fit");
  if (!(bin_deg > 0) || bin_deg > 90 || std::abs(360.0 / bin_deg - std::round(360.0 / bin_deg)) > 1e-9)
    fail("command line", "--bin", fmt::format("{:g}", bin_deg), "must divide 360 degrees (e.g. 10, 12, 15)");
  const auto ax = axes(plane);
  const int nb = static_cast<int>(std::lround(360.0 / bin_deg));
  const double dth = 2 * kPi / nb;
  RoseFit r;
  r.contacts = in.normal.size();
  std::vector<double> count(nb, 0), fsum(nb, 0);
  double c2 = 0, s2 = 0, w = 0;
  for (size_t k = 0; k < in.normal.size(); ++k) {
    const auto& n = in.normal[k];
    const double a = n[ax[0]], b = n[ax[1]];
    if (a == 0 && b == 0)
      continue; // normal out of the plane
    const double th = std::atan2(b, a);
    c2 += std::cos(2 * th);
    s2 += std::sin(2 * th);
    w += 1;
    for (double t : {th, th + kPi}) { // n and -n
      double u = std::fmod(t, 2 * kPi);
      if (u < 0)
        u += 2 * kPi;
      const int bin = std::min(nb - 1, static_cast<int>(u / dth));
      count[bin] += 1;
      fsum[bin] += in.fn.empty() ? 0.0 : in.fn[k];
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r.fabric[i][j] += n[i] * n[j];
  }
  if (w == 0)
    fail("roses", "every contact normal is perpendicular to the plane " + plane);
  c2 /= w;
  s2 /= w;
  r.ac = 2 * std::sqrt(c2 * c2 + s2 * s2);
  r.theta_c = 0.5 * std::atan2(s2, c2);
  if (r.theta_c < 0)
    r.theta_c += kPi;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.fabric[i][j] /= static_cast<double>(in.normal.size());
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.anisotropy[i][j] = 7.5 * (r.fabric[i][j] - (i == j ? (r.fabric[0][0] + r.fabric[1][1] + r.fabric[2][2]) / 3 : 0.0));
  double fsum_all = 0, fc = 0, fs = 0;
  for (int b = 0; b < nb; ++b) {
    const double th = (b + 0.5) * dth;
    r.bin_centre.push_back(th);
    r.frequency.push_back(count[b] / (2 * w * dth));
    const double mean = count[b] > 0 ? fsum[b] / count[b] : 0.0;
    r.mean_force.push_back(mean);
    fsum_all += mean;
    fc += mean * std::cos(2 * th);
    fs += mean * std::sin(2 * th);
  }
  r.f0 = dth / (2 * kPi) * fsum_all;
  if (r.f0 > 0) {
    const double re = dth / (kPi * r.f0) * fc, im = dth / (kPi * r.f0) * fs;
    r.an = std::sqrt(re * re + im * im);
    r.theta_n = 0.5 * std::atan2(im, re);
    if (r.theta_n < 0)
      r.theta_n += kPi;
  }
  return r;
}

RoseInput select_contacts(const Frame& f, const std::string& kind, double z_lo, double z_hi) {
  if (kind != "all" && kind != "aggregate" && kind != "grid" && kind != "wall")
    fail("command line", "--contacts", kind, "not one of: all, aggregate, grid, wall");
  RoseInput in;
  auto is_grid = [&](int id) { return (f.flags[id] & 2) != 0; };
  for (size_t c = 0; c < f.cids.size(); ++c) {
    const auto& p = f.cpoint[c];
    if (p[2] < z_lo || p[2] > z_hi)
      continue;
    const bool wall = f.ckind[c] == 1;
    const bool g = !wall && (is_grid(f.cids[c][0]) != is_grid(f.cids[c][1]));
    const bool agg = !wall && !is_grid(f.cids[c][0]) && !is_grid(f.cids[c][1]);
    if ((kind == "wall" && !wall) || (kind == "grid" && !g) || (kind == "aggregate" && !agg))
      continue;
    in.normal.push_back(f.cnormal[c]);
    in.fn.push_back(f.cfn[c]);
  }
  return in;
}

void write_rose_table(const std::string& csv, const RoseFit& r) {
  AtomicPath out(csv);
  {
    std::ofstream f(out.tmp());
    f << fmt::format("# contacts {}; fabric fit a_c = {:.5f}, theta_c = {:.3f} deg; force fit f0 = "
                     "{:.6g} N, a_n = {:.5f}, theta_n = {:.3f} deg\n",
                     r.contacts, r.ac, r.theta_c * 180 / kPi, r.f0, r.an, r.theta_n * 180 / kPi);
    f << fmt::format("# fabric phi_ij: {:.5f} {:.5f} {:.5f} / {:.5f} {:.5f} {:.5f} / {:.5f} {:.5f} {:.5f}\n",
                     r.fabric[0][0], r.fabric[0][1], r.fabric[0][2], r.fabric[1][0], r.fabric[1][1],
                     r.fabric[1][2], r.fabric[2][0], r.fabric[2][1], r.fabric[2][2]);
    f << "theta [deg],frequency [1/rad],fit frequency [1/rad],mean normal force [N],fit force [N]\n";
    for (size_t b = 0; b < r.bin_centre.size(); ++b) {
      const double th = r.bin_centre[b];
      f << fmt::format("{:.4f},{:.6g},{:.6g},{:.6g},{:.6g}\n", th * 180 / kPi, r.frequency[b],
                       (1 + r.ac * std::cos(2 * (th - r.theta_c))) / (2 * kPi), r.mean_force[b],
                       r.f0 * (1 + r.an * std::cos(2 * (th - r.theta_n))));
    }
  }
  out.commit();
}

void write_rose_figure(const std::string& png, const RoseFit& r, const std::string& title) {
  // Wedges as closed polygons; the fits as curves; both panels to the same angular convention.
  const std::string wedges = png + ".wedges.tmp", fits = png + ".fits.tmp";
  {
    std::ofstream w(wedges), c(fits);
    const double half = (r.bin_centre.size() > 1 ? r.bin_centre[1] - r.bin_centre[0] : 0.1) / 2;
    for (size_t b = 0; b < r.bin_centre.size(); ++b) {
      const double t0 = r.bin_centre[b] - half, t1 = r.bin_centre[b] + half;
      w << fmt::format("0 0 0 0\n{} {} {} {}\n{} {} {} {}\n0 0 0 0\n\n", r.frequency[b] * std::cos(t0),
                       r.frequency[b] * std::sin(t0), r.mean_force[b] * std::cos(t0),
                       r.mean_force[b] * std::sin(t0), r.frequency[b] * std::cos(t1),
                       r.frequency[b] * std::sin(t1), r.mean_force[b] * std::cos(t1),
                       r.mean_force[b] * std::sin(t1));
    }
    for (int k = 0; k <= 360; ++k) {
      const double t = k * kPi / 180;
      const double fr = (1 + r.ac * std::cos(2 * (t - r.theta_c))) / (2 * kPi);
      const double ff = r.f0 * (1 + r.an * std::cos(2 * (t - r.theta_n)));
      c << fmt::format("{} {} {} {}\n", fr * std::cos(t), fr * std::sin(t), ff * std::cos(t), ff * std::sin(t));
    }
  }
  double fmax = 0, qmax = 0;
  for (size_t b = 0; b < r.frequency.size(); ++b) {
    fmax = std::max(fmax, r.frequency[b]);
    qmax = std::max(qmax, r.mean_force[b]);
  }
  fmax = std::max(fmax, (1 + r.ac) / (2 * kPi)) * 1.1;
  qmax = std::max(qmax, r.f0 * (1 + r.an)) * 1.1;
  const std::string script = fmt::format(
      R"GP(set terminal pngcairo size 1200,620 font "sans,11"
set output '@OUT@'
set multiplot layout 1,2 title "{title}"
set size ratio -1
set style fill transparent solid 0.45 border lc rgb '#1f4e79'
unset key
set title "contact normals: a_c = {ac:.3f}, {{/Symbol q}}_c = {tc:.1f} deg (1/rad)"
set xrange [-{fm}:{fm}]
set yrange [-{fm}:{fm}]
plot '{w}' using 1:2 with filledcurves closed lc rgb '#1f77b4', '{c}' using 1:2 with lines lw 2 lc rgb '#d62728'
set title "mean normal force: a_n = {an:.3f}, {{/Symbol q}}_n = {tn:.1f} deg (N)"
set xrange [-{qm}:{qm}]
set yrange [-{qm}:{qm}]
plot '{w}' using 3:4 with filledcurves closed lc rgb '#ff7f0e', '{c}' using 3:4 with lines lw 2 lc rgb '#d62728'
unset multiplot
)GP",
      fmt::arg("title", title), fmt::arg("ac", r.ac), fmt::arg("tc", r.theta_c * 180 / kPi),
      fmt::arg("an", r.an), fmt::arg("tn", r.theta_n * 180 / kPi), fmt::arg("fm", fmax),
      fmt::arg("qm", qmax), fmt::arg("w", wedges), fmt::arg("c", fits));
  try {
    render_gnuplot(script, png);
  } catch (...) {
    std::remove(wedges.c_str());
    std::remove(fits.c_str());
    throw;
  }
  std::remove(wedges.c_str());
  std::remove(fits.c_str());
}

} // namespace interlock::postproc
