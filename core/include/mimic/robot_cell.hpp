// The robot the program is for: safety envelope, speed limit, tool, user frame and I/O mapping
// (issue 5, point 8). A shared resource of kind `robot`.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

namespace mimic {

enum class EnvelopePolicy : uint8_t { fail, clip };

struct RobotCell {
  std::string name = "demonstrator";
  Eigen::Vector3d workspace_min_mm{700, -500, 0};  // robot base frame
  Eigen::Vector3d workspace_max_mm{1700, 500, 400};
  double max_tcp_speed_mm_s = 1500.0;
  EnvelopePolicy envelope_policy = EnvelopePolicy::fail;
  Eigen::Isometry3d marker_from_tcp = Eigen::Isometry3d::Identity();  // tool: TCP in marker frame
  bool has_user_frame = false;
  Eigen::Isometry3d base_from_user = Eigen::Isometry3d::Identity();
  std::map<std::string, int> outputs;  // demonstration signal -> robot digital output number
  std::vector<double> pl_mm;  // MOTOMAN: blending distance of PL=0,1,2,... in mm
};

}  // namespace mimic
