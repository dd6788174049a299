#include "mimic/geometry/sphere_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace mimic {

SphereFit fit_sphere_algebraic(std::span<const Eigen::Vector3d> points_mm) {
  SphereFit out;
  const size_t n = points_mm.size();
  if (n < 4) return out;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points_mm) mean += p;
  mean /= static_cast<double>(n);
  // Normal equations of eq. 4.8 on centred points: (A^T A) theta = A^T b (eq. 4.9).
  Eigen::Matrix4d AtA = Eigen::Matrix4d::Zero();
  Eigen::Vector4d Atb = Eigen::Vector4d::Zero();
  double scale2 = 0.0;
  for (const auto& p : points_mm) {
    const Eigen::Vector3d q = p - mean;
    const Eigen::Vector4d a(1.0, 2 * q.x(), 2 * q.y(), 2 * q.z());
    AtA.noalias() += a * a.transpose();
    Atb += a * q.squaredNorm();
    scale2 += q.squaredNorm();
  }
  if (!AtA.allFinite() || !(scale2 > 0.0)) return out;
  // Coplanar points make A rank-deficient: check the conditioning of the spatial block, relative
  // to the spread of the points.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(AtA.bottomRightCorner<3, 3>());
  if (!(es.eigenvalues()(0) > 1e-10 * es.eigenvalues()(2))) return out;
  const Eigen::Vector4d theta = AtA.ldlt().solve(Atb);
  const double r2 = theta(0) + theta.tail<3>().squaredNorm();  // -kappa + |c|^2
  if (!(r2 > 0.0) || !theta.allFinite()) return out;
  out.centre_mm = mean + theta.tail<3>();
  out.radius_mm = std::sqrt(r2);
  double sum = 0.0, mx = 0.0;
  for (const auto& p : points_mm) {
    const double d = std::abs((p - out.centre_mm).norm() - out.radius_mm);
    sum += d * d;
    mx = std::max(mx, d);
  }
  out.shell_rms_mm = std::sqrt(sum / static_cast<double>(n));
  out.shell_max_mm = mx;
  out.ok = true;
  return out;
}

}  // namespace mimic
