#include "interlock/postproc/fields.hpp"

#include "interlock/core/error.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace interlock::postproc {

std::vector<SectionRow> section_displacement(const Frame& f0, const Frame& f, double y0, double half) {
  if (f0.pos.size() > f.pos.size())
    fail("fields", "the reference frame holds more spheres than the measured one (spheres never go: is it a later frame?)");
  std::vector<SectionRow> out;
  for (size_t i = 0; i < f0.pos.size(); ++i) { // spheres added after the reference are left out
    if (std::abs(f0.pos[i][1] - y0) > half)
      continue;
    out.push_back({static_cast<int>(i), f0.pos[i][0], f0.pos[i][2], f.pos[i][0] - f0.pos[i][0],
                   f.pos[i][2] - f0.pos[i][2], f.rot[i][1] - f0.rot[i][1]});
  }
  if (out.empty())
    fail("fields", "--section-y", fmt::format("{:g} m", y0), "no sphere within the section slab");
  return out;
}

std::vector<HeightBin> wall_force_profile(const Frame& f, int wall, double bin) {
  if (wall < 0 || static_cast<size_t>(wall) >= f.wpoint.size())
    fail("fields", "--wall", std::to_string(wall), "no such wall in the frame");
  double zlo = 1e300, zhi = -1e300;
  for (size_t c = 0; c < f.cids.size(); ++c)
    if (f.ckind[c] == 1 && f.cids[c][1] == wall) {
      zlo = std::min(zlo, f.cpoint[c][2]);
      zhi = std::max(zhi, f.cpoint[c][2]);
    }
  if (zlo > zhi)
    fail("fields", "--wall", std::to_string(wall), "no contacts on that wall in the frame");
  const int nb = std::max(1, static_cast<int>(std::ceil((zhi - zlo) / bin + 1e-9)));
  std::vector<HeightBin> out(nb);
  for (int b = 0; b < nb; ++b)
    out[b].z = zlo + (b + 0.5) * bin;
  for (size_t c = 0; c < f.cids.size(); ++c)
    if (f.ckind[c] == 1 && f.cids[c][1] == wall) {
      const int b = std::min(nb - 1, static_cast<int>((f.cpoint[c][2] - zlo) / bin));
      out[b].force += f.cfn[c];
      ++out[b].contacts;
    }
  return out;
}

PlateMotion plate_motion(const Frame& f0, const Frame& f, int body) {
  auto fit = [&](const Frame& fr, Eigen::Vector3d& c, Eigen::Vector3d& n) {
    std::vector<Eigen::Vector3d> p;
    for (size_t i = 0; i < fr.pos.size(); ++i)
      if (fr.body[i] == body)
        p.emplace_back(fr.pos[i][0], fr.pos[i][1], fr.pos[i][2]);
    if (p.size() < 3)
      fail("fields", "--plate-body", std::to_string(body), "fewer than 3 spheres in that body");
    c.setZero();
    for (const auto& q : p)
      c += q / static_cast<double>(p.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& q : p)
      cov += (q - c) * (q - c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    n = es.eigenvectors().col(0);
    if (n[2] < 0)
      n = -n;
  };
  Eigen::Vector3d c0, n0, c, n;
  fit(f0, c0, n0);
  fit(f, c, n);
  PlateMotion m;
  m.settlement = c0[2] - c[2];
  m.tilt_deg = std::acos(std::clamp(n.dot(n0), -1.0, 1.0)) * 180 / 3.14159265358979323846;
  return m;
}

} // namespace interlock::postproc
