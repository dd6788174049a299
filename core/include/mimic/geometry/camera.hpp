// Pinhole camera with Brown distortion (thesis §3.3.1; OpenCV's model and coefficient order
// k1 k2 p1 p2 k3). x_camera = R * x_world + t, world = robot base frame, millimetres.
#pragma once

#include <Eigen/Core>
#include <optional>

namespace mimic {

struct CameraModel {
  int width = 0, height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 5, 1> dist = Eigen::Matrix<double, 5, 1>::Zero();  // k1 k2 p1 p2 k3
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // camera_from_world rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // camera_from_world translation, mm

  Eigen::Matrix<double, 3, 4> projection() const;  // P = K [R | t], undistorted
  Eigen::Vector3d centre_world_mm() const;         // -R^T t
};

// Pixel of a world point, distortion applied; nullopt behind the camera.
std::optional<Eigen::Vector2d> project(const CameraModel& cam, const Eigen::Vector3d& world_mm);

// Normalised distortion-free image coordinates (x/z, y/z) of a distorted pixel (iterative
// inversion of the Brown model).
Eigen::Vector2d undistort_normalised(const CameraModel& cam, const Eigen::Vector2d& pixel);
// The same, re-projected through K: the pixel an ideal pinhole camera would have seen.
Eigen::Vector2d undistort_pixel(const CameraModel& cam, const Eigen::Vector2d& pixel);

}  // namespace mimic
