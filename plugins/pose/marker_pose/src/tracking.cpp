#include "mimic/marker_pose/tracking.hpp"

#include <Eigen/Geometry>

#include "mimic/geometry/rotation.hpp"

namespace mimic::marker_pose {

void MotionModel::update(const TimedPose& p) {
  if (last_ && last_->frame == p.frame - 1)
    previous_ = last_;
  else
    previous_.reset();
  last_ = p;
}

std::optional<RigidPose> MotionModel::predict(int64_t frame, double t_s) const {
  if (!last_ || frame <= last_->frame || frame - last_->frame > max_gap_frames_)
    return std::nullopt;
  if (!previous_ || last_->t_s <= previous_->t_s) return last_->pose;
  const double k = (t_s - last_->t_s) / (last_->t_s - previous_->t_s);
  RigidPose p;
  p.t = last_->pose.t + k * (last_->pose.t - previous_->pose.t);
  // Constant angular velocity: the last rotation increment (world frame), scaled.
  const Eigen::Quaterniond dq(last_->pose.R * previous_->pose.R.transpose());
  const Eigen::Vector3d w = rotation_vector(dq) * k;
  p.R = quaternion_from_rotation_vector(w).toRotationMatrix() * last_->pose.R;
  return p;
}

double MotionModel::predicted_step_mm(double t_s) const {
  if (!last_ || !previous_ || last_->t_s <= previous_->t_s) return 0.0;
  const double k = (t_s - last_->t_s) / (last_->t_s - previous_->t_s);
  return k * (last_->pose.t - previous_->pose.t).norm();
}

bool within_motion_limits(const RigidPose& predicted, const RigidPose& found,
                          const MotionLimits& limits, double step_mm) {
  return (predicted.t - found.t).norm() <= limits.max_jump_mm + 2.0 * step_mm &&
         rotation_angle_deg(predicted.R, found.R) <= limits.max_jump_deg;
}

}  // namespace mimic::marker_pose
