// The tool calibration file (TOOL.yaml): where the tool's tip is in the marker frame, found by a
// pivot calibration (the tip held in a fixed divot while the marker turns about it). Written by
// the `pivot_calibration` stage, read by the `robot` resource's `tool_file`, where the tip becomes
// the translation of marker_from_tcp (the TCP in the marker frame, thesis §3.2, §4.3.1.6).
//
// TOOL.yaml (plain YAML):
//   tip_mm: [x, y, z]      tip in the marker frame, mm (required when read)
//   pivot_mm: [x, y, z]    the divot in the tracker's world (the robot base frame), mm
//   rms_mm: r              RMS distance of the used poses' tip from the divot, mm
//   max_mm: m              the largest such distance, mm
//   poses_used: n          poses in the final fit
//   poses_rejected: k      poses rejected as outliers
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>

namespace mimic {

struct ToolCalibration {
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Zero();    // marker frame
  Eigen::Vector3d pivot_mm = Eigen::Vector3d::Zero();  // world (robot base) frame
  double rms_mm = 0.0;
  double max_mm = 0.0;
  int poses_used = 0;
  int poses_rejected = 0;
};

std::string format_tool_yaml(const ToolCalibration& tool);
// Throws std::runtime_error naming the file (and the line) when it cannot be read, is not YAML,
// or has no tip_mm of 3 finite numbers; the other keys are read when present.
ToolCalibration read_tool_yaml(const std::filesystem::path& file);
ToolCalibration parse_tool_yaml(const std::string& text, const std::string& where);

}  // namespace mimic
