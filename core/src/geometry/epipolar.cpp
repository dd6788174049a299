#include "mimic/geometry/epipolar.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mimic/geometry/rotation.hpp"

namespace mimic {

Eigen::Matrix3d fundamental_from_projections(const Matrix34d& P1, const Matrix34d& P2) {
  // Camera centre of P1: the right null vector of P1 (eq. 3.19's c).
  // Dynamic-size SVD: the fixed 3x4 instantiation trips gcc's -Wmaybe-uninitialized; this runs
  // once per camera pair, not per frame.
  const Eigen::MatrixXd P1d = P1;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(P1d, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(2) > 1e-12 * s(0))) {
    throw std::invalid_argument(
        "fundamental_from_projections: the first projection matrix has rank < 3");
  }
  const Eigen::Vector4d c1 = svd.matrixV().col(3);
  // P1^+ = P1^T (P1 P1^T)^-1, evaluated as V S^-1 U^T: forming P1 P1^T squares the condition
  // number, which with translations in mm (entries ~1e6) costs ~6 digits.
  const Eigen::Matrix<double, 4, 3> P1_pinv =
      svd.matrixV().leftCols<3>() * s.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  const Eigen::Vector3d e2 = P2 * c1;  // the epipole in image 2
  if (!(e2.norm() > 1e-12 * P2.norm())) {
    throw std::invalid_argument("fundamental_from_projections: the two cameras share one centre");
  }
  Eigen::Matrix3d F = skew(e2) * P2 * P1_pinv;
  const double n = F.norm();
  if (!(n > 0.0) || !std::isfinite(n)) {
    throw std::invalid_argument("fundamental_from_projections: the two cameras share one centre");
  }
  return F / n;
}

Eigen::Vector3d epipolar_line(const Eigen::Matrix3d& F, const Eigen::Vector2d& p1) {
  Eigen::Vector3d l = F * p1.homogeneous();
  const double n = l.head<2>().norm();
  return n > 0.0 ? Eigen::Vector3d(l / n) : Eigen::Vector3d::Zero();
}

double epipolar_distance_px(const Eigen::Matrix3d& F, const Eigen::Vector2d& p1,
                            const Eigen::Vector2d& p2) {
  const Eigen::Vector3d l = F * p1.homogeneous();
  const double n = l.head<2>().norm();
  if (!(n > 0.0)) return std::numeric_limits<double>::infinity();
  return std::abs(l.dot(p2.homogeneous())) / n;
}

double symmetric_epipolar_distance_px(const Eigen::Matrix3d& F, const Eigen::Vector2d& p1,
                                      const Eigen::Vector2d& p2) {
  return std::max(epipolar_distance_px(F, p1, p2), epipolar_distance_px(F.transpose(), p2, p1));
}

}  // namespace mimic
