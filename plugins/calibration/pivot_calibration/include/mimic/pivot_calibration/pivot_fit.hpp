// Pivot calibration: the operator holds the tool's tip in a fixed divot and turns the tool about
// it while the marker is tracked. Every pose (R_i, t_i) maps the tip, fixed in the marker frame,
// onto the divot, fixed in the world:  R_i p_tip + t_i = p_pivot.  Stacked over the poses,
//     [ R_i  -I ] [ p_tip ; p_pivot ] = -t_i      (3n x 6)
// is solved in the least-squares sense (SVD). Poses whose residual |R_i p_tip + t_i - p_pivot|
// is far above the median are rejected and the fit repeated. Frames as in thesis §3.2 and
// §4.3.1.6: x_world = R x_marker + t, world = the robot base frame.
//
// The system is degenerate when the poses turn about one axis only (the tip is then known only
// up to a line along that axis) or hardly turn at all: its smallest singular value divided by
// sqrt(n), which is sqrt(1 - s_max(mean R_i)), goes to 0. Below `min_conditioning` the fit fails
// with a message that says the rotation is too small, instead of returning a number.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mimic::pivot_calibration {

struct PivotPose {
  int64_t frame = 0;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world_from_marker rotation
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();            // marker origin in the world
};

struct PivotSettings {
  int min_poses = 20;              // fewer (after rejection): an error
  double min_conditioning = 0.05;  // smallest singular value / sqrt(n); ±30° of tilt gives ~0.15
  double reject_factor = 4.0;      // reject residuals above this many times the median residual
  double reject_floor_mm = 0.05;   // ... but never below this (exact data has a zero median)
  int max_rounds = 10;             // reject-and-refit rounds
};

struct PivotFit {
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Zero();    // marker frame
  Eigen::Vector3d pivot_mm = Eigen::Vector3d::Zero();  // world frame
  double rms_mm = 0, max_mm = 0;                       // residuals of the used poses
  double conditioning = 0;                             // smallest singular value / sqrt(n)
  double rotation_spread_deg = 0;                      // largest angle between a pose and the mean
  std::vector<int64_t> rejected_frames;                // outliers, in input order
  size_t poses_used = 0;
};

// A fit that cannot be trusted: too few poses, too little rotation, a non-finite pose.
struct PivotError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The least-squares solution for the given poses, without rejection; also its conditioning.
PivotFit solve_pivot(const std::vector<PivotPose>& poses);

// The robust fit: solve, reject poses with large residuals, solve again until nothing changes.
// Throws PivotError (saying which condition failed and by how much) instead of returning a fit
// from too few poses or a degenerate rotation.
PivotFit fit_pivot(const std::vector<PivotPose>& poses, const PivotSettings& settings);

// |R_i p_tip + t_i - p_pivot| for every pose.
std::vector<double> pivot_residuals_mm(const std::vector<PivotPose>& poses, const PivotFit& fit);

// The largest angle between a pose's rotation and the chordal mean of all rotations, degrees.
double rotation_spread_deg(const std::vector<PivotPose>& poses);

}  // namespace mimic::pivot_calibration
