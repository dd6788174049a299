// Joint bundle adjustment of every camera of a rig on grid observations (thesis §4.2 extended to
// the full camera model of §3.3.1, eq. 3.14-3.16): per camera fx, fy, cx, cy, Brown distortion
// k1 k2 p1 p2 k3 and the pose (R, t); optionally the grid nodes themselves, held near the
// positions the robot reported by a prior of the robot's repeatability. Solved with Ceres
// (Levenberg-Marquardt, Schur complement over the nodes), with a robust loss on the image
// residuals and rejection of the observations that stay far off.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "mimic/geometry/camera.hpp"

namespace mimic::grid_calibration {

struct Observation {
  int camera = 0;
  int node = 0;                                     // index into the node list passed alongside
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // distorted image, px
};

struct BundleOptions {
  double loss_scale_px = 1.0;  // Cauchy loss scale on the image residual
  // An observation whose final residual exceeds max(outlier_px, outlier_sigmas x robust sigma)
  // is rejected and the problem solved again without it (up to `rejection_rounds` times).
  double outlier_px = 2.0;
  double outlier_sigmas = 5.0;
  int rejection_rounds = 3;
  // Errors in variables: the nodes are free but tied to the reported positions with this
  // standard deviation (the robot's repeatability); 0 keeps them fixed at the reported positions.
  double node_sigma_mm = 0.1;
  double pixel_sigma_px = 0.2;  // the detections' standard deviation, weighs the node prior
  bool distortion = true;       // false: a pinhole model (distortion stays zero)
  int max_iterations = 200;
};

struct CameraResiduals {
  int used = 0;
  double rms_px = 0.0, max_px = 0.0;
};

struct BundleResult {
  bool ok = false;
  std::string reason;
  std::vector<CameraModel> cameras;        // the adjusted rig (skew zero)
  std::vector<Eigen::Vector3d> nodes_mm;   // the adjusted nodes (the reported ones when fixed)
  std::vector<bool> inlier;                // per observation
  std::vector<CameraResiduals> residuals;  // per camera, over the inliers
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
};

// Image residual of every observation (distorted image, px), through mimic::project.
std::vector<double> reprojection_errors_px(std::span<const CameraModel> cameras,
                                           std::span<const Eigen::Vector3d> nodes_mm,
                                           std::span<const Observation> observations);

// `start`: one camera per index used in `observations` (e.g. from the DLT). The rig in the result
// keeps each camera's width and height.
BundleResult bundle_adjust(std::span<const CameraModel> start,
                           std::span<const Eigen::Vector3d> nodes_mm,
                           std::span<const Observation> observations, const BundleOptions& options);

}  // namespace mimic::grid_calibration
