// Linear triangulation from N >= 2 views (thesis §3.3.2, extended to N cameras as in §4.3.1.4).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "mimic/geometry/camera.hpp"
#include "mimic/geometry/epipolar.hpp"

namespace mimic {

struct Triangulation {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  bool ok = false;  // false: fewer than two views, degenerate rays, or point at infinity
};

// Homogeneous DLT: for each view, the rows u P3 - P1 and v P3 - P2 (each row scaled to unit norm);
// X is the right singular vector of the smallest singular value (SVD of the 2N x 4 matrix; the
// same solution as cv::triangulatePoints for two views, up to the row scaling). `pixels` are the
// undistorted coordinates matching each P (pixels with P = K [R|t], or normalised coordinates with
// P = [R|t]).
Triangulation triangulate_dlt(std::span<const Matrix34d> projections,
                              std::span<const Eigen::Vector2d> pixels);

// Inhomogeneous linear triangulation: the same rows as triangulate_dlt with X = (x, y, z, 1), a
// 3-unknown least-squares problem solved through its 3x3 normal equations. Equal to the DLT for
// exact data; on noisy data it differs at the noise level. Far better conditioned than an
// eigen-solve of the 4x4 A^T A when the translation column is in mm (that squares a ~1e6
// condition number), and ~10x faster than the SVD: this is the per-frame path.
Triangulation triangulate_linear(std::span<const Matrix34d> projections,
                                 std::span<const Eigen::Vector2d> pixels);

// Triangulation from distorted pixels of calibrated cameras: undistorts to normalised coordinates
// (better conditioned than pixels) then triangulate_linear with P = [R|t]. `cameras[i]` saw
// `pixels_px[i]`. ok is also false when the point lies behind any camera.
Triangulation triangulate(std::span<const CameraModel* const> cameras,
                          std::span<const Eigen::Vector2d> pixels_px);

// RMS over the views of |undistorted observation - pinhole reprojection| in pixels (the
// undistorted image, so that no distortion Jacobian is needed; differs from the distorted-image
// residual by the local distortion scale, < 1 % for the lenses of thesis §5.2.1).
double reprojection_rms_px(std::span<const CameraModel* const> cameras,
                           std::span<const Eigen::Vector2d> pixels_px, const Eigen::Vector3d& X);

}  // namespace mimic
