// Optimal rotation between two paired point sets (thesis §4.3.1.6, eq. 4.11, Kabsch [69]).
#pragma once

#include <Eigen/Core>
#include <span>

namespace mimic {

struct RigidFit {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  // q ~ R p + t
  double rms = 0.0;                             // RMS of |R p + t - q|
  bool ok = false;  // false: fewer than 3 pairs or (near) collinear points
};

// R minimising sum |R (p_i - p̄) - (q_i - q̄)|^2: A = P^T Q (centred), A = U S V^T,
// d = sign(det(V U^T)), R = V diag(1, 1, d) U^T (the reflection guard of eq. 4.11);
// t = q̄ - R p̄. `from` and `to` must have the same size.
RigidFit kabsch(std::span<const Eigen::Vector3d> from, std::span<const Eigen::Vector3d> to);

}  // namespace mimic
