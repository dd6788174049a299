// Linear camera calibration from 2D <-> 3D correspondences (thesis §4.2, eq. 4.1): the projection
// matrix P as the null vector of the 2n x 12 system G p = 0, and its decomposition P = K [R | t]
// (thesis eq. 3.15-3.16).
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>

#include "mimic/geometry/camera.hpp"
#include "mimic/geometry/epipolar.hpp"

namespace mimic::grid_calibration {

enum class DltNormalisation {
  none,    // the thesis' plain DLT: G built from pixels and millimetres as they are
  hartley  // Hartley's normalisation: both point sets centred and scaled (sqrt 2, sqrt 3) first
};

struct DltResult {
  bool ok = false;
  std::string reason;  // why not: too few points, coplanar points, rank-deficient system
  Matrix34d P = Matrix34d::Zero();
};

// Needs at least 6 correspondences whose world points are not coplanar (a plane leaves P
// undetermined: thesis §3.3.3, item 4). The solution is the right singular vector of the smallest
// singular value of G, mapped back through the normalisations.
DltResult estimate_dlt(std::span<const Eigen::Vector3d> world_mm,
                       std::span<const Eigen::Vector2d> pixels,
                       DltNormalisation normalisation = DltNormalisation::hartley);

// Smallest over largest singular value of the centred world points: 0 for coplanar (or collinear)
// points, about 0.4 for the grid's box of 1000 x 1000 x 400 mm.
double depth_ratio(std::span<const Eigen::Vector3d> world_mm);

struct Decomposition {
  bool ok = false;
  std::string reason;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // upper triangular, positive diagonal, K(2,2)=1
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // proper rotation, camera_from_world
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // mm
};

// RQ decomposition of the left 3x3 block of P (sign of P chosen so that det > 0, i.e. the camera
// looks at the points it was fitted to). Fails when that block is singular.
Decomposition decompose_projection(const Matrix34d& P);

// The camera of a decomposition (no distortion), sized width x height.
CameraModel camera_from_decomposition(const Decomposition& d, int width, int height);

}  // namespace mimic::grid_calibration
