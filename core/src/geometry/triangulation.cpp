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
  if (n < 2 || pixels.size() != n) return out;
  // A^T A accumulated row by row: its eigenvector of the smallest eigenvalue is the right
  // singular vector of A for the smallest singular value, with a 4x4 solve instead of a 2N x 4 SVD.
  Eigen::Matrix4d AtA = Eigen::Matrix4d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const auto& P = projections[i];
    const Eigen::Vector2d& p = pixels[i];
    if (!p.allFinite()) return out;
    for (int r = 0; r < 2; ++r) {
      Eigen::RowVector4d row = p(r) * P.row(2) - P.row(r);
      const double norm = row.norm();
      if (!(norm > 0.0)) return out;
      row /= norm;
      AtA.noalias() += row.transpose() * row;
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(AtA);
  if (es.info() != Eigen::Success) return out;
  const Eigen::Vector4d X = es.eigenvectors().col(0);
  // Degenerate rays (parallel, or one camera) leave two near-zero eigenvalues.
  const Eigen::Vector4d ev = es.eigenvalues();
  if (!(ev(1) > 1e-14 * std::max(ev(3), 1e-300))) return out;
  if (std::abs(X(3)) < 1e-12 * X.head<3>().norm()) return out;
  out.point = X.head<3>() / X(3);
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
  out = triangulate_dlt(std::span<const Matrix34d>(P, n), std::span<const Eigen::Vector2d>(x, n));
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
