// Atomic writing of an estimated rig calibration. See calibration_file.hpp.
#include "mimic/calibration_file/calibration_file.hpp"

#include <opencv2/core/persistence.hpp>
#include <stdexcept>
#include <system_error>

#include "mimic/trajectory_io.hpp"

namespace fs = std::filesystem;

namespace mimic::calibration_file {

fs::path report_path_for(const fs::path& calibration_file) {
  fs::path p = calibration_file;
  p.replace_extension(".report.txt");
  return p;
}

void write_calibration_result(const RigCalibrationResult& result, const fs::path& file) {
  validate_rig_calibration(result.rig, "calibration to write to " + file.string());
  const fs::path part = file.string() + ".part";
  std::error_code ec;
  try {
    write_rig_calibration(result.rig, part);
    cv::FileStorage store(part.string(), cv::FileStorage::APPEND | cv::FileStorage::FORMAT_YAML);
    if (!store.isOpened()) throw std::runtime_error("cannot be reopened to add the fit figures");
    store << "calibration_model" << result.model;
    for (size_t i = 0; i < result.fit.size(); ++i) {
      const std::string k = "camera_" + std::to_string(i) + "_";
      const auto& f = result.fit[i];
      store << k + "nodes_used" << f.nodes_used << k + "nodes_skipped" << f.nodes_skipped
            << k + "nodes_rejected" << f.nodes_rejected << k + "nodes_held_out" << f.nodes_held_out
            << k + "rms_px" << f.rms_px << k + "max_px" << f.max_px;
    }
    store.release();
    read_rig_calibration(part);        // what was written reads back as a valid calibration
  } catch (const std::exception& e) {  // cv::Exception is one too
    fs::remove(part, ec);
    throw std::runtime_error("calibration " + file.string() + ": not written: " + e.what());
  }
  // The report first: a calibration file never stands beside the report of another run.
  if (!result.report.empty()) write_text_file(report_path_for(file), result.report);
  fs::rename(part, file, ec);
  if (ec) {
    fs::remove(part, ec);
    throw std::runtime_error("calibration " + file.string() + ": cannot be renamed into place (" +
                             ec.message() + ")");
  }
}

}  // namespace mimic::calibration_file
