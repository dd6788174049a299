#include "mimic/geometry/kabsch.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace mimic {

RigidFit kabsch(std::span<const Eigen::Vector3d> from, std::span<const Eigen::Vector3d> to) {
  RigidFit out;
  const size_t n = from.size();
  if (n < 3 || to.size() != n) return out;
  Eigen::Vector3d pm = Eigen::Vector3d::Zero(), qm = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    pm += from[i];
    qm += to[i];
  }
  pm /= static_cast<double>(n);
  qm /= static_cast<double>(n);
  // Covariance A = P^T Q of the centred sets (eq. 4.11, step 2).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) A.noalias() += (from[i] - pm) * (to[i] - qm).transpose();
  if (!A.allFinite()) return out;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  // Collinear points leave the rotation about their line free: two zero singular values.
  if (!(s(1) > 1e-9 * std::max(s(0), 1e-300))) return out;
  const Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  const double d = (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0;  // reflection guard
  out.R = V * Eigen::Vector3d(1.0, 1.0, d).asDiagonal() * U.transpose();
  out.t = qm - out.R * pm;
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) sum += (out.R * from[i] + out.t - to[i]).squaredNorm();
  out.rms = std::sqrt(sum / static_cast<double>(n));
  out.ok = true;
  return out;
}

}  // namespace mimic
