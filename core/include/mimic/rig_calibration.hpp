// The rig calibration file: OpenCV cv::FileStorage YAML, a contract with every OpenCV user.
// Keys: image_width, image_height, camera_count, and per camera i: camera_<i>_K (3x3),
// camera_<i>_dist (1x5), camera_<i>_R (3x3), camera_<i>_t (3x1, mm), optional colour classes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mimic/geometry/camera.hpp"

namespace mimic {

// A hue interval of one colour class as seen by one camera (thesis §5.2.2.1). Intervals may wrap
// through 0 (red: 340..20).
struct HueClass {
  std::string colour;  // a name from the marker's colour set
  double hue_min_deg = 0.0;
  double hue_max_deg = 0.0;
};

struct RigCalibration {
  int image_width = 0, image_height = 0;
  std::vector<CameraModel> cameras;
  std::vector<std::vector<HueClass>> hue_classes;  // per camera; empty = use the marker's defaults
};

// Throws std::runtime_error naming the file and the key on any problem (missing camera, wrong
// matrix size, singular K or non-orthonormal R).
RigCalibration read_rig_calibration(const std::filesystem::path& file);
void write_rig_calibration(const RigCalibration& rig, const std::filesystem::path& file);

}  // namespace mimic
