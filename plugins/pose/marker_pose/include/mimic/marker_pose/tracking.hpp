// Frame to frame: a constant-velocity prediction of the pose from the last two poses, and the
// test of a found pose against what that motion model allows.
#pragma once

#include <cstdint>
#include <optional>

#include "mimic/marker_pose/geometry.hpp"

namespace mimic::marker_pose {

struct TimedPose {
  RigidPose pose;
  double t_s = 0.0;
  int64_t frame = 0;
};

class MotionModel {
 public:
  // Predictions reach at most `max_gap_frames` frames past the last pose (lost frames between).
  explicit MotionModel(int max_gap_frames = 3) : max_gap_frames_(max_gap_frames) {}
  void reset() { last_.reset(), previous_.reset(); }
  // A pose of frame `p.frame`; the velocity is taken from two poses of consecutive frames only.
  void update(const TimedPose& p);
  // The pose at t_s: the last one moved on by the last velocity (translation and rotation
  // vector per second); the last pose when no velocity is known. Empty without a pose within
  // max_gap_frames before `frame`.
  std::optional<RigidPose> predict(int64_t frame, double t_s) const;
  // How far the prediction for `t_s` moves the last position (mm): a reversal of the motion
  // misses the prediction by up to twice this.
  double predicted_step_mm(double t_s) const;

 private:
  int max_gap_frames_;
  std::optional<TimedPose> last_, previous_;
};

struct MotionLimits {
  double max_jump_mm = 15.0;  // a found pose farther from the prediction is re-identified
  double max_jump_deg = 10.0;
};

// |found - predicted| within max_jump_mm plus twice the predicted step (a reversal of a pass at
// speed), and the rotation within max_jump_deg (turns do not reverse that fast, and the rotation
// of few LEDs is noisy enough to inflate a step-based allowance).
bool within_motion_limits(const RigidPose& predicted, const RigidPose& found,
                          const MotionLimits& limits, double step_mm = 0.0);

}  // namespace mimic::marker_pose
