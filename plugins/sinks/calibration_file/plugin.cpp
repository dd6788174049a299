// calibration_file sink: writes an estimated rig calibration and its evaluation report
// (calibration_file.hpp).
#include <cstdio>
#include <mimic/calibration_file/calibration_file.hpp>
#include <mimic/plugin.hpp>

namespace {

using namespace mimic;

struct CalibrationFileOptions {
  std::string path;
};

class CalibrationFile : public Stage {
 public:
  using Options = CalibrationFileOptions;
  static void declare(StageSpec& s) {
    s.name("calibration_file")
        .doc(
            "writes an estimated rig calibration (OpenCV FileStorage YAML, with per-camera fit "
            "figures) and its evaluation report beside it (CALIB.yaml -> CALIB.report.txt)");
    s.input<RigCalibrationResult>("calibration");
    s.bind_path("path", &Options::path).output().required().doc("the calibration file to write");
  }
  CalibrationFile(const StageContext&, const Options& o) : path_(o.path) {}
  void process(const Input& in, Emitter&) override {
    calibration_file::write_calibration_result(in.packet.get<RigCalibrationResult>(), path_);
    std::fprintf(stderr, "calibration_file: wrote %s and %s\n", path_.c_str(),
                 calibration_file::report_path_for(path_).c_str());
    written_ = true;
  }
  void finish(Emitter& out) override {
    if (!written_) out.warn("calibration_file: no calibration arrived; " + path_ + " not written");
  }

 private:
  std::string path_;
  bool written_ = false;
};

}  // namespace

MIMIC_PLUGIN("calibration_file", "estimated rig calibration file writer") {
  registrar.add_stage<CalibrationFile>();
}
