// Algebraic sphere fit (thesis §4.3.1.5, eq. 4.8-4.9).
#pragma once

#include <Eigen/Core>
#include <span>

namespace mimic {

struct SphereFit {
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();
  double radius_mm = 0.0;
  double shell_rms_mm = 0.0;  // RMS of |p - centre| - radius over the points
  double shell_max_mm = 0.0;  // max of ||p - centre| - radius|
  bool ok = false;            // false: fewer than 4 points or (near) coplanar points
};

// Solves A theta = b in the least-squares sense (eq. 4.9) with A rows [1 2x 2y 2z],
// theta = [-kappa xc yc zc], b = x^2+y^2+z^2, kappa = |c|^2 - r^2 (eq. 4.8). The points are
// shifted to their centroid first: the algebraic residual |p-c|^2 - r^2 is translation invariant,
// so the solution is the same, and far from the origin the normal equations stay well conditioned.
SphereFit fit_sphere_algebraic(std::span<const Eigen::Vector3d> points_mm);

}  // namespace mimic
