// Pinhole camera with Brown distortion (thesis §3.3.1, eq. 3.14-3.16; OpenCV's model and
// coefficient order k1 k2 p1 p2 k3). x_camera = R * x_world + t, world = robot base frame,
// millimetres. Pixel centres are at integer coordinates (OpenCV's convention): pixel (0, 0) covers
// [-0.5, 0.5] x [-0.5, 0.5].
#pragma once

#include <Eigen/Core>
#include <optional>

namespace mimic {

struct CameraModel {
  int width = 0, height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // eq. 3.15: [fx skew cx; 0 fy cy; 0 0 1]
  Eigen::Matrix<double, 5, 1> dist = Eigen::Matrix<double, 5, 1>::Zero();  // k1 k2 p1 p2 k3
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // camera_from_world rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // camera_from_world translation, mm

  Eigen::Matrix<double, 3, 4> projection() const;  // P = K [R | t], undistorted (eq. 3.16)
  Eigen::Vector3d centre_world_mm() const;         // -R^T t
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world_mm) const { return R * world_mm + t; }
  bool has_distortion() const { return !dist.isZero(0.0); }
};

// Pixel of a world point, distortion applied; nullopt behind the camera (z <= 1e-9 mm). Points
// outside the image are projected all the same: the caller decides about the image bounds.
std::optional<Eigen::Vector2d> project(const CameraModel& cam, const Eigen::Vector3d& world_mm);

// The same for a point already in camera coordinates (mm).
std::optional<Eigen::Vector2d> project_camera(const CameraModel& cam,
                                              const Eigen::Vector3d& camera_mm);

// Brown model on normalised coordinates (x/z, y/z): the distorted normalised point, as in
// OpenCV: r2 = x^2 + y^2, radial = 1 + k1 r2 + k2 r2^2 + k3 r2^3,
// x' = x radial + 2 p1 x y + p2 (r2 + 2 x^2), y' = y radial + p1 (r2 + 2 y^2) + 2 p2 x y.
Eigen::Vector2d distort_normalised(const Eigen::Matrix<double, 5, 1>& dist,
                                   const Eigen::Vector2d& xy);

// Normalised distortion-free image coordinates (x/z, y/z) of a distorted pixel (iterative
// inversion of the Brown model: fixed-point start, then Gauss-Newton on the forward model until
// the residual is below 1e-12; accurate to far better than 1e-6 px inside the image).
Eigen::Vector2d undistort_normalised(const CameraModel& cam, const Eigen::Vector2d& pixel);
// The same, re-projected through K: the pixel an ideal pinhole camera would have seen.
Eigen::Vector2d undistort_pixel(const CameraModel& cam, const Eigen::Vector2d& pixel);

// Unit direction, in world coordinates, of the ray from the camera centre through a (distorted)
// pixel.
Eigen::Vector3d pixel_ray_world(const CameraModel& cam, const Eigen::Vector2d& pixel);

}  // namespace mimic
