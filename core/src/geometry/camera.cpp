// Pinhole + Brown camera model (thesis §3.3.1). See camera.hpp for the conventions.
#include "mimic/geometry/camera.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace mimic {

Eigen::Matrix<double, 3, 4> CameraModel::projection() const {
  Eigen::Matrix<double, 3, 4> Rt;
  Rt.leftCols<3>() = R;
  Rt.col(3) = t;
  return K * Rt;
}

Eigen::Vector3d CameraModel::centre_world_mm() const { return -R.transpose() * t; }

Eigen::Vector2d distort_normalised(const Eigen::Matrix<double, 5, 1>& d,
                                   const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
          y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y};
}

namespace {

// Jacobian of distort_normalised with respect to (x, y).
Eigen::Matrix2d distort_jacobian(const Eigen::Matrix<double, 5, 1>& d, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double dradial_dr2 = d[0] + r2 * (2.0 * d[1] + 3.0 * r2 * d[4]);
  Eigen::Matrix2d J;
  // d r2 / dx = 2x, d r2 / dy = 2y
  J(0, 0) = radial + x * dradial_dr2 * 2.0 * x + 2.0 * d[2] * y + d[3] * (2.0 * x + 4.0 * x);
  J(0, 1) = x * dradial_dr2 * 2.0 * y + 2.0 * d[2] * x + d[3] * 2.0 * y;
  J(1, 0) = y * dradial_dr2 * 2.0 * x + d[2] * 2.0 * x + 2.0 * d[3] * y;
  J(1, 1) = radial + y * dradial_dr2 * 2.0 * y + d[2] * (2.0 * y + 4.0 * y) + 2.0 * d[3] * x;
  return J;
}

// Normalised (distorted) coordinates of a pixel: K^-1 applied to (u, v, 1).
Eigen::Vector2d pixel_to_normalised(const Eigen::Matrix3d& K, const Eigen::Vector2d& pixel) {
  const double fx = K(0, 0), skew = K(0, 1), cx = K(0, 2), fy = K(1, 1), cy = K(1, 2);
  const double y = (pixel.y() - cy) / fy;
  const double x = (pixel.x() - cx - skew * y) / fx;
  return {x, y};
}

Eigen::Vector2d normalised_to_pixel(const Eigen::Matrix3d& K, const Eigen::Vector2d& xy) {
  return {K(0, 0) * xy.x() + K(0, 1) * xy.y() + K(0, 2), K(1, 1) * xy.y() + K(1, 2)};
}

}  // namespace

std::optional<Eigen::Vector2d> project_camera(const CameraModel& cam,
                                              const Eigen::Vector3d& camera_mm) {
  if (!(camera_mm.z() > 1e-9)) return std::nullopt;
  const Eigen::Vector2d xy(camera_mm.x() / camera_mm.z(), camera_mm.y() / camera_mm.z());
  return normalised_to_pixel(cam.K, distort_normalised(cam.dist, xy));
}

std::optional<Eigen::Vector2d> project(const CameraModel& cam, const Eigen::Vector3d& world_mm) {
  return project_camera(cam, cam.to_camera(world_mm));
}

Eigen::Vector2d undistort_normalised(const CameraModel& cam, const Eigen::Vector2d& pixel) {
  const Eigen::Vector2d target = pixel_to_normalised(cam.K, pixel);
  if (!cam.has_distortion()) return target;
  // Fixed-point start (OpenCV's undistortPoints scheme): x = (x_d - tangential(x)) / radial(x).
  const auto& d = cam.dist;
  Eigen::Vector2d xy = target;
  for (int i = 0; i < 5; ++i) {
    const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    if (!(std::abs(radial) > 1e-6)) break;
    const double dx = 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
    const double dy = d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
    xy = Eigen::Vector2d((target.x() - dx) / radial, (target.y() - dy) / radial);
  }
  // Gauss-Newton on distort(xy) = target: quadratic convergence once close.
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d r = distort_normalised(d, xy) - target;
    if (r.squaredNorm() < 1e-24) break;
    const Eigen::Matrix2d J = distort_jacobian(d, xy);
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) break;
    xy -= J.inverse() * r;
  }
  return xy;
}

Eigen::Vector2d undistort_pixel(const CameraModel& cam, const Eigen::Vector2d& pixel) {
  return normalised_to_pixel(cam.K, undistort_normalised(cam, pixel));
}

Eigen::Vector3d pixel_ray_world(const CameraModel& cam, const Eigen::Vector2d& pixel) {
  const Eigen::Vector2d xy = undistort_normalised(cam, pixel);
  return (cam.R.transpose() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)).normalized();
}

}  // namespace mimic
