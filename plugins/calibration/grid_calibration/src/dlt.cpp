// Linear calibration: eq. 4.1 with optional Hartley normalisation, and P = K [R | t]. See dlt.hpp.
#include "mimic/grid_calibration/dlt.hpp"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>

namespace mimic::grid_calibration {

namespace {

// Similarity T with T x the centred point set scaled to mean distance sqrt(dim) from the origin.
template <int D>
Eigen::Matrix<double, D + 1, D + 1> normaliser(std::span<const Eigen::Matrix<double, D, 1>> pts) {
  Eigen::Matrix<double, D, 1> c = Eigen::Matrix<double, D, 1>::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  double mean_dist = 0.0;
  for (const auto& p : pts) mean_dist += (p - c).norm();
  mean_dist /= static_cast<double>(pts.size());
  const double s = mean_dist > 0.0 ? std::sqrt(static_cast<double>(D)) / mean_dist : 1.0;
  Eigen::Matrix<double, D + 1, D + 1> T = Eigen::Matrix<double, D + 1, D + 1>::Identity();
  T.template topLeftCorner<D, D>() *= s;
  T.template topRightCorner<D, 1>() = -s * c;
  return T;
}

}  // namespace

double depth_ratio(std::span<const Eigen::Vector3d> world_mm) {
  if (world_mm.size() < 3) return 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : world_mm) c += p;
  c /= static_cast<double>(world_mm.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& p : world_mm) S += (p - c) * (p - c).transpose();
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues();
  if (!(ev(2) > 0.0)) return 0.0;
  return std::sqrt(std::max(ev(0), 0.0) / ev(2));
}

DltResult estimate_dlt(std::span<const Eigen::Vector3d> world_mm,
                       std::span<const Eigen::Vector2d> pixels, DltNormalisation normalisation) {
  DltResult r;
  const size_t n = world_mm.size();
  if (n != pixels.size()) {
    r.reason = "world points and pixels differ in number";
    return r;
  }
  if (n < 6) {
    r.reason = std::to_string(n) + " correspondences, a DLT needs at least 6";
    return r;
  }
  if (depth_ratio(world_mm) < 1e-3) {
    r.reason = "the world points are coplanar (a DLT needs depth)";
    return r;
  }
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  Eigen::Matrix4d U = Eigen::Matrix4d::Identity();
  if (normalisation == DltNormalisation::hartley) {
    T = normaliser<2>(pixels);
    U = normaliser<3>(world_mm);
  }
  // Eq. 4.1, one pair of rows per correspondence: [X^T 0 -u X^T; 0 X^T -v X^T] p = 0.
  Eigen::MatrixXd G(2 * n, 12);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector4d X = U * world_mm[i].homogeneous();
    const Eigen::Vector3d x = T * pixels[i].homogeneous();
    const double u = x(0) / x(2), v = x(1) / x(2);
    G.row(2 * i) << X.transpose(), Eigen::RowVector4d::Zero(), -u * X.transpose();
    G.row(2 * i + 1) << Eigen::RowVector4d::Zero(), X.transpose(), -v * X.transpose();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  if (!(s(10) > 1e-12 * s(0))) {
    r.reason = "the linear system is rank deficient (points on a line or a plane)";
    return r;
  }
  const Eigen::VectorXd p = svd.matrixV().col(11);
  Matrix34d Pn;
  Pn << p.segment<4>(0).transpose(), p.segment<4>(4).transpose(), p.segment<4>(8).transpose();
  r.P = T.inverse() * Pn * U;
  r.P /= r.P.norm();
  if (!r.P.allFinite()) {
    r.reason = "the solution is not finite";
    return r;
  }
  r.ok = true;
  return r;
}

Decomposition decompose_projection(const Matrix34d& P_in) {
  Decomposition d;
  Matrix34d P = P_in;
  Eigen::Matrix3d M = P.leftCols<3>();
  const double det = M.determinant();
  if (!std::isfinite(det) || std::abs(det) < 1e-300) {
    d.reason = "the projection matrix has a singular 3x3 block";
    return d;
  }
  if (det < 0) {
    P = -P;
    M = -M;
  }
  // RQ from QR of the row-reversed matrix: with E the exchange matrix, (E M)^T = Q' R' gives
  // M = (E R'^T E)(E Q'^T), upper triangular times orthogonal.
  Eigen::Matrix3d E;
  E << 0, 0, 1, 0, 1, 0, 1, 0, 0;
  Eigen::HouseholderQR<Eigen::Matrix3d> qr((E * M).transpose());
  const Eigen::Matrix3d Rq = qr.matrixQR().triangularView<Eigen::Upper>();
  const Eigen::Matrix3d Q = qr.householderQ();
  Eigen::Matrix3d K = E * Rq.transpose() * E;
  Eigen::Matrix3d R = E * Q.transpose();
  const Eigen::Vector3d sign(K(0, 0) < 0 ? -1 : 1, K(1, 1) < 0 ? -1 : 1, K(2, 2) < 0 ? -1 : 1);
  K = K * sign.asDiagonal();
  R = sign.asDiagonal() * R;
  if (R.determinant() < 0) {  // det M > 0 and det K > 0 make this impossible but for rounding
    d.reason = "the decomposition gives an improper rotation";
    return d;
  }
  const double scale = K(2, 2);
  d.t = K.inverse() * P.col(3);
  K /= scale;
  d.K = K;
  d.R = R;
  d.ok = K.allFinite() && R.allFinite() && d.t.allFinite();
  if (!d.ok) d.reason = "the decomposition is not finite";
  return d;
}

CameraModel camera_from_decomposition(const Decomposition& d, int width, int height) {
  CameraModel c;
  c.width = width;
  c.height = height;
  c.K = d.K;
  c.R = d.R;
  c.t = d.t;
  return c;
}

}  // namespace mimic::grid_calibration
