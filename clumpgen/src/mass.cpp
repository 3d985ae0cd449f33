// Mass properties of a homogeneous closed polyhedron (Kallay 2006; Mirtich 1996; Eberly).
#include "interlock/clumpgen/mesh.hpp"
#include "interlock/core/error.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

namespace interlock::clumpgen {

MassProperties mass_properties(const Mesh& m, const std::string& source) {
  // Accumulate about a point near the mesh (its first vertex) to limit round-off.
  const Eigen::Vector3d o(m.v[0][0], m.v[0][1], m.v[0][2]);
  double v6 = 0;
  Eigen::Vector3d C = Eigen::Vector3d::Zero();
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& t : m.f) {
    const Eigen::Vector3d a = Eigen::Vector3d(m.v[t[0]][0], m.v[t[0]][1], m.v[t[0]][2]) - o;
    const Eigen::Vector3d b = Eigen::Vector3d(m.v[t[1]][0], m.v[t[1]][1], m.v[t[1]][2]) - o;
    const Eigen::Vector3d c = Eigen::Vector3d(m.v[t[2]][0], m.v[t[2]][1], m.v[t[2]][2]) - o;
    const double v = a.dot(b.cross(c));
    const Eigen::Vector3d d = a + b + c;
    v6 += v;
    C += v * d;
    S += v * (a * a.transpose() + b * b.transpose() + c * c.transpose() + d * d.transpose());
  }
  if (!(v6 > 0))
    fail(source, "volume", fmt::format("{:g}", v6 / 6),
         "not positive: the mesh is open or oriented inward");
  MassProperties p;
  p.volume = v6 / 6;
  const Eigen::Vector3d c = C / (4 * v6);
  const Eigen::Matrix3d Pi = S / 120 - p.volume * c * c.transpose();
  const Eigen::Matrix3d I = Pi.trace() * Eigen::Matrix3d::Identity() - Pi;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      p.inertia[i][j] = I(i, j);
  const Eigen::Vector3d cw = c + o;
  p.centroid = {cw[0], cw[1], cw[2]};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  Eigen::Matrix3d R = es.eigenvectors(); // columns; eigenvalues ascending
  if (R.determinant() < 0)
    R.col(2) = -R.col(2);
  for (int k = 0; k < 3; ++k) {
    p.principal_moments[k] = es.eigenvalues()[k];
    p.principal_axes[k] = {R(0, k), R(1, k), R(2, k)};
  }
  return p;
}

} // namespace interlock::clumpgen
