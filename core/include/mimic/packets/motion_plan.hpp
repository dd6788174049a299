// A robot-independent program: linear moves with speeds and blending, and I/O actions between
// them (thesis §4.4.2-4.4.3). Every writer takes this one input.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mimic/packet.hpp"

namespace mimic {

struct LinearMove {
  // TCP pose in the robot base frame (or the user frame when the plan says so)
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double speed_mm_s = 0.0;
  double blend_mm = 0.0;  // 0 = stop exactly at the point (fine)
};

struct SetOutput {
  int output = 0;  // robot digital output number
  bool on = false;
};

struct Wait {
  double duration_s = 0.0;
};

struct PlanStep {
  enum class Kind : uint8_t { move, set_output, wait } kind = Kind::move;
  LinearMove move;
  SetOutput set_output;
  Wait wait;
};

struct MotionPlan {
  std::string name = "MIMIC";  // program name before each language's own naming rules
  bool in_user_frame = false;  // positions are in the robot cell's user frame
  std::vector<PlanStep> steps;
};
MIMIC_PACKET_TYPE(MotionPlan, "motion_plan");

}  // namespace mimic
