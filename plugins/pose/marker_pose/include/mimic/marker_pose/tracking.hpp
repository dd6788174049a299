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
  void reset() { last_.reset(), previous_.reset(); }
  // A pose of frame `p.frame`; a gap since the last one (a lost frame) restarts the history.
  void update(const TimedPose& p);
  // The pose at t_s: the last one moved on by the last velocity (translation and rotation
  // vector per second); the last pose when only one is known. Empty without a pose of frame
  // `frame - 1`.
  std::optional<RigidPose> predict(int64_t frame, double t_s) const;

 private:
  std::optional<TimedPose> last_, previous_;
};

struct MotionLimits {
  double max_jump_mm = 15.0;   // a found pose farther from the prediction is re-identified
  double max_jump_deg = 10.0;
};

bool within_motion_limits(const RigidPose& predicted, const RigidPose& found,
                          const MotionLimits& limits);

}  // namespace mimic::marker_pose
