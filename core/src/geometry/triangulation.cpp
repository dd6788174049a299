#include "mimic/geometry/triangulation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace mimic {

Triangulation triangulate_dlt(std::span<const Matrix34d> projections,
                              std::span<const Eigen::Vector2d> pixels) {
  Triangulation out;
  const size_t n = projections.size();
  if (n < 2 || pixels.size() != n || n > 64) return out;
  Eigen::Matrix<double, Eigen::Dynamic, 4, 0, 128, 4> A(2 * n, 4);
  for (size_t i = 0; i < n; ++i) {
    const auto& P = projections[i];
    const Eigen::Vector2d& p = pixels[i];
    if (!p.allFinite()) return out;
    for (int r = 0; r < 2; ++r) {
      Eigen::RowVector4d row = p(r) * P.row(2) - P.row(r);
      const double norm = row.norm();
      if (!(norm > 0.0)) return out;
      A.row(2 * i + r) = row / norm;
    }
  }
  Eigen::JacobiSVD<decltype(A)> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d s = svd.singularValues();
  // Degenerate rays (parallel, or one camera twice) leave two near-zero singular values.
  if (!(s(2) > 1e-9 * s(0))) return out;
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X(3)) < 1e-12 * X.head<3>().norm()) return out;
  out.point = X.head<3>() / X(3);
  out.ok = out.point.allFinite();
  return out;
}

Triangulation triangulate_linear(std::span<const Matrix34d> projections,
                                 std::span<const Eigen::Vector2d> pixels) {
  Triangulation out;
  const size_t n = projections.size();
  if (n < 2 || pixels.size() != n) return out;
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const auto& P = projections[i];
    const Eigen::Vector2d& p = pixels[i];
    if (!p.allFinite()) return out;
    for (int r = 0; r < 2; ++r) {
      const Eigen::RowVector4d row = p(r) * P.row(2) - P.row(r);
      const Eigen::Vector3d a = row.head<3>().transpose();
      const double norm = a.norm();
      if (!(norm > 0.0)) return out;
      AtA.noalias() += a * a.transpose() / (norm * norm);
      Atb -= a * (row(3) / (norm * norm));
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(AtA);
  // Parallel rays: the direction along them is unconstrained.
  if (!(es.eigenvalues()(0) > 1e-10 * es.eigenvalues()(2))) return out;
  out.point = AtA.ldlt().solve(Atb);
  out.ok = out.point.allFinite();
  return out;
}

Triangulation triangulate(std::span<const CameraModel* const> cameras,
                          std::span<const Eigen::Vector2d> pixels_px) {
  Triangulation out;
  const size_t n = cameras.size();
  if (n < 2 || pixels_px.size() != n) return out;
  Matrix34d P_small[8];
  std::vector<Matrix34d> P_big;
  Eigen::Vector2d x_small[8];
  std::vector<Eigen::Vector2d> x_big;
  Matrix34d* P = P_small;
  Eigen::Vector2d* x = x_small;
  if (n > 8) {
    P_big.resize(n);
    x_big.resize(n);
    P = P_big.data();
    x = x_big.data();
  }
  for (size_t i = 0; i < n; ++i) {
    P[i].leftCols<3>() = cameras[i]->R;
    P[i].col(3) = cameras[i]->t;
    x[i] = undistort_normalised(*cameras[i], pixels_px[i]);
  }
  out =
      triangulate_linear(std::span<const Matrix34d>(P, n), std::span<const Eigen::Vector2d>(x, n));
  if (!out.ok) return out;
  for (size_t i = 0; i < n; ++i) {
    if ((cameras[i]->R * out.point + cameras[i]->t).z() <= 0.0) {
      out.ok = false;
      break;
    }
  }
  return out;
}

double reprojection_rms_px(std::span<const CameraModel* const> cameras,
                           std::span<const Eigen::Vector2d> pixels_px, const Eigen::Vector3d& X) {
  const size_t n = std::min(cameras.size(), pixels_px.size());
  if (n == 0) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const CameraModel& c = *cameras[i];
    const Eigen::Vector3d xc = c.R * X + c.t;
    const Eigen::Vector2d proj = (c.K * (xc / xc.z())).head<2>();
    sum += (proj - undistort_pixel(c, pixels_px[i])).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(n));
}

}  // namespace mimic
