// Six-DoF marker pose (thesis §4.3.1.5-4.3.1.6).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "mimic/packet.hpp"

namespace mimic {

enum class PoseStatus : uint8_t { ok, lost };

struct MarkerPose {
  int64_t frame = 0;
  double t_s = 0.0;
  // x_world = orientation * x_marker + position_mm; world is the robot base frame, x_marker the
  // coordinates of the marker file.
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  PoseStatus status = PoseStatus::lost;
  std::string lost_reason;  // empty when ok
  int leds_used = 0;
  double rms_px = 0.0;
};
MIMIC_PACKET_TYPE(MarkerPose, "pose");

}  // namespace mimic
