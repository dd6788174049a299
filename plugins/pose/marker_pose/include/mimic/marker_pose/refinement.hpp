// Refinement of a pose on the image observations: the robust reprojection cost (its residual and
// analytic Jacobian) apart from the solver that minimises it.
//
// The solver is a small Levenberg-Marquardt over the 6-DoF pose rather than Ceres: a tracked
// frame has 10-40 residuals of 6 unknowns, and bench_pose measures Ceres (BM_Refine_Ceres:
// automatic derivatives, Huber loss, dense QR) at about five times the time of this solver
// (BM_Refine_Analytic) on the same 16 views from the same start, both reaching the true pose,
// against an online budget of 0.2 ms for the whole chain per stereo frame set.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "mimic/marker_pose/geometry.hpp"
#include "mimic/marker_pose/verification.hpp"

namespace mimic::marker_pose {

struct ReprojectionObservation {
  Eigen::Vector3d x_marker_mm = Eigen::Vector3d::Zero();
  int camera = 0;
  Eigen::Vector2d focal_xy = Eigen::Vector2d::Zero();  // undistorted observation, (fx x, fy y)
  int led = -1;
};

// r = (fx X/Z, fy Y/Z) - focal_xy with (X, Y, Z) = R_c (R x + t) + t_c; the Jacobian is with
// respect to a left rotation increment w (R <- exp(w) R) and the translation: J = [-J_w [Rx]x,
// J_w], J_w = d r / d x_world.
class ReprojectionCost {
 public:
  ReprojectionCost(std::span<const PinholeCamera> cameras, double huber_px);

  Eigen::Vector2d residual(const RigidPose& pose, const ReprojectionObservation& o,
                           Eigen::Matrix<double, 2, 6>* jacobian = nullptr) const;
  // sum of the Huber loss rho(|r|) (quadratic below huber_px, linear above).
  double cost(const RigidPose& pose, std::span<const ReprojectionObservation> obs) const;
  // Gauss-Newton normal equations of the iteratively reweighted (Huber) least squares.
  void normal_equations(const RigidPose& pose, std::span<const ReprojectionObservation> obs,
                        Eigen::Matrix<double, 6, 6>* H, Eigen::Matrix<double, 6, 1>* g) const;
  double rms_px(const RigidPose& pose, std::span<const ReprojectionObservation> obs) const;

 private:
  std::span<const PinholeCamera> cameras_;
  double huber_px_;
};

struct SolverOptions {
  int max_iterations = 15;
};

struct SolveReport {
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
};

// Levenberg-Marquardt from `pose` (updated in place); stops when no damping gives a lower cost,
// the step is negligible, or after max_iterations.
SolveReport solve_pose_lm(const ReprojectionCost& cost,
                          std::span<const ReprojectionObservation> obs, RigidPose* pose,
                          const SolverOptions& options);

// |r| of every observation at `pose` (px), appended to per_camera[o.camera].
void append_residuals_px(const ReprojectionCost& cost, const RigidPose& pose,
                         std::span<const ReprojectionObservation> obs,
                         std::vector<std::vector<double>>* per_camera);

// One observation per matched view of a verification (the blob's undistorted position).
std::vector<ReprojectionObservation> observations_of(const Verification& v,
                                                     const MarkerGeometry& marker,
                                                     std::span<const CameraImage> images);

// The rotation exp(w) of a rotation vector (rad).
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w);

}  // namespace mimic::marker_pose
