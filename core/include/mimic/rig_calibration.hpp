// The rig calibration file: OpenCV cv::FileStorage YAML, a contract with every OpenCV user.
// Keys: image_width, image_height, camera_count, and per camera i = 0 .. camera_count-1:
//   camera_<i>_K     3x3 intrinsics (thesis eq. 3.15)
//   camera_<i>_dist  1x5 Brown coefficients, OpenCV order k1 k2 p1 p2 k3 (5x1 is accepted too)
//   camera_<i>_R     3x3 rotation, camera_from_world
//   camera_<i>_t     3x1 translation, mm:  x_camera = R * x_world + t, world = robot base frame
//   camera_<i>_hue_classes (optional) a sequence of maps {colour: red, min_deg: 340, max_deg: 20}
// Written by OpenCV (Python: fs = cv2.FileStorage(f, cv2.FILE_STORAGE_WRITE);
// fs.write("camera_0_K", K) ...) it reads here unchanged, and the other way round.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mimic/geometry/camera.hpp"
#include "mimic/resource_kind.hpp"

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

  // Hue classes of camera i, empty when the file has none for it.
  const std::vector<HueClass>& camera_hue_classes(size_t i) const;
};
MIMIC_RESOURCE_KIND(RigCalibration, "rig_calibration");

// Throws std::runtime_error naming the file and the key on any problem (missing camera, wrong
// matrix size, singular K or non-orthonormal R).
RigCalibration read_rig_calibration(const std::filesystem::path& file);
// Throws std::runtime_error naming the file when it cannot be written, or when the rig itself is
// inconsistent (the same checks as reading).
void write_rig_calibration(const RigCalibration& rig, const std::filesystem::path& file);

// The checks of read_rig_calibration on a rig in memory; `where` prefixes every message.
void validate_rig_calibration(const RigCalibration& rig, const std::string& where);

// The resource kind `rig_calibration` (field `calibration`: the file) loads a
// std::shared_ptr<const RigCalibration>; it is registered by core (builtin_resources.hpp).

}  // namespace mimic
