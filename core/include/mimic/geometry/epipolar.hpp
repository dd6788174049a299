// Two-view epipolar geometry (thesis §3.3.2). Pixels here are undistorted (ideal pinhole) pixels:
// undistort first with undistort_pixel() from camera.hpp.
#pragma once

#include <Eigen/Core>

namespace mimic {

using Matrix34d = Eigen::Matrix<double, 3, 4>;

// Fundamental matrix F with p2^T F p1 = 0 for every world point seen at p1 by P1 and p2 by P2
// (eq. 3.17). Eq. 3.19: F = [P2 c1]x P2 P1^+, c1 the centre of camera 1 (the null vector of P1),
// P1^+ = P1^T (P1 P1^T)^-1. Normalised to unit Frobenius norm. Throws std::invalid_argument when
// P1 has rank < 3 (no camera centre).
Eigen::Matrix3d fundamental_from_projections(const Matrix34d& P1, const Matrix34d& P2);

// Epipolar line l2 = F p1 in image 2 (a, b, c with a u + b v + c = 0), scaled to a^2 + b^2 = 1 so
// that l2 . (u, v, 1) is a signed distance in pixels. A zero line (p1 at the epipole) stays zero.
Eigen::Vector3d epipolar_line(const Eigen::Matrix3d& F, const Eigen::Vector2d& p1);

// Distance (px) of p2 from the epipolar line of p1 (eq. 3.18).
double epipolar_distance_px(const Eigen::Matrix3d& F, const Eigen::Vector2d& p1,
                            const Eigen::Vector2d& p2);

// max(distance of p2 from F p1, distance of p1 from F^T p2): symmetric, so the matcher's
// threshold means the same whichever camera of the pair is called first.
double symmetric_epipolar_distance_px(const Eigen::Matrix3d& F, const Eigen::Vector2d& p1,
                                      const Eigen::Vector2d& p2);

}  // namespace mimic
