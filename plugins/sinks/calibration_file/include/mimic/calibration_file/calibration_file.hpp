// Writing an estimated rig calibration: the rig calibration file (rig_calibration.hpp, the
// OpenCV FileStorage contract) plus, per camera, the figures of its fit:
//   camera_<i>_nodes_used, camera_<i>_nodes_skipped, camera_<i>_nodes_rejected,
//   camera_<i>_nodes_held_out, camera_<i>_rms_px, camera_<i>_max_px, and calibration_model,
// and the evaluation report beside it (report_path_for). Both files are written to
// `<file>.part` and renamed, so a reader never sees half a file and a failed write leaves the
// previous good file in place.
#pragma once

#include <filesystem>

#include "mimic/packets/rig_calibration_result.hpp"

namespace mimic::calibration_file {

// CALIB.yaml -> CALIB.report.txt (the extension replaced; appended when there is none).
std::filesystem::path report_path_for(const std::filesystem::path& calibration_file);

// Throws std::runtime_error naming the file when the result is not a valid rig calibration or
// when writing fails; the destination is then untouched.
void write_calibration_result(const RigCalibrationResult& result,
                              const std::filesystem::path& file);

}  // namespace mimic::calibration_file
