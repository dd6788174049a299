// poses_csv: marker poses -> the pose CSV of mimic/trajectory_io.hpp, one row per pose as it
// arrives, written under <path>.part and renamed to <path> at the end of the stream (a reader
// never sees half a file).
#include <mimic/packets/pose.hpp>
#include <mimic/part_file.hpp>
#include <mimic/plugin.hpp>
#include <mimic/trajectory_io.hpp>
#include <stdexcept>

namespace {

struct PosesCsvOptions {
  std::string path;
};

class PosesCsv : public mimic::Stage {
 public:
  using Options = PosesCsvOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("poses_csv").doc("writes marker poses as CSV: " + std::string(mimic::kPoseCsvHeader));
    s.input<mimic::MarkerPose>("pose");
    s.bind_path("path", &Options::path).output().required().doc("output CSV file (mm, s)");
  }
  PosesCsv(const mimic::StageContext&, const Options& o) : out_(o.path, "poses_csv") {
    out_.stream() << mimic::kPoseCsvHeader << '\n';
  }
  void process(const mimic::Input& in, mimic::Emitter&) override {
    out_.stream() << mimic::format_pose_row(in.packet.get<mimic::MarkerPose>()) << '\n';
    out_.check();
  }
  void finish(mimic::Emitter&) override { out_.commit(); }

 private:
  mimic::PartFile out_;
};

}  // namespace

MIMIC_PLUGIN("poses_csv", "Pose CSV sink") { registrar.add_stage<PosesCsv>(); }
