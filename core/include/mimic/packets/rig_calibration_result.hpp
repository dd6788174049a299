// A rig calibration estimated by a calibration stage (thesis §4.2, §5.2.1), on its way to the sink
// that writes it: the calibration itself, per-camera fit figures that are written beside the
// standard keys, and a human-readable report of the evaluation.
#pragma once

#include <string>
#include <vector>

#include "mimic/packet.hpp"
#include "mimic/rig_calibration.hpp"

namespace mimic {

struct CameraFitSummary {
  int nodes_used = 0;      // observations that entered the final fit
  int nodes_skipped = 0;   // nodes the camera did not see (out of view, two candidates, ...)
  int nodes_rejected = 0;  // observations rejected as outliers by the fit
  int nodes_held_out = 0;  // seen, but kept out of the fit for the evaluation
  double rms_px = 0.0;     // reprojection RMS over the used observations (distorted image)
  double max_px = 0.0;     // largest reprojection residual of a used observation
};

struct RigCalibrationResult {
  RigCalibration rig;
  std::string model;                  // "bundle" or "dlt"
  std::vector<CameraFitSummary> fit;  // per camera, as rig.cameras
  std::string report;                 // the evaluation, plain text, written beside the file
};
MIMIC_PACKET_TYPE(RigCalibrationResult, "rig_calibration_result");

}  // namespace mimic
