// The peer to compare with: OpenCV's calibrateCamera on the same 2D <-> 3D correspondences, one
// camera at a time, seeded with the DLT's intrinsics (a non-planar target needs a guess:
// CALIB_USE_INTRINSIC_GUESS), the same five Brown coefficients.
#pragma once

#include <Eigen/Core>
#include <span>

#include "mimic/geometry/camera.hpp"

namespace mimic::grid_calibration {

struct OpenCvCalibration {
  bool ok = false;
  CameraModel camera;
  double rms_px = 0.0;  // as returned by calibrateCamera
};

OpenCvCalibration calibrate_camera_opencv(const CameraModel& start,
                                          std::span<const Eigen::Vector3d> world_mm,
                                          std::span<const Eigen::Vector2d> pixels);

}  // namespace mimic::grid_calibration
