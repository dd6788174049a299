// poses_csv: marker poses -> CSV (issue 4, point 5).
#include <fstream>
#include <mimic/packets/pose.hpp>
#include <mimic/plugin.hpp>
#include <stdexcept>

#include "poses_csv_format.hpp"

namespace {

class PosesCsv : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("poses_csv")
        .doc("writes marker poses as CSV: " + std::string(mimic::poses_csv::kHeader));
    s.input<mimic::MarkerPose>("pose");
    s.required("path", mimic::ParamType::path).doc("output CSV file (mm, s)");
  }
  explicit PosesCsv(const mimic::StageContext& ctx)
      : path_(ctx.params.string("path")), out_(path_) {
    if (!out_) throw std::runtime_error("poses_csv: cannot write " + path_);
    out_ << mimic::poses_csv::kHeader << '\n';
  }
  void process(const mimic::Input& in, mimic::Emitter&) override {
    out_ << mimic::poses_csv::format_row(in.packet.get<mimic::MarkerPose>()) << '\n';
    if (!out_) throw std::runtime_error("poses_csv: writing " + path_ + " failed");
  }
  void finish(mimic::Emitter&) override {
    out_.flush();
    if (!out_) throw std::runtime_error("poses_csv: writing " + path_ + " failed");
  }

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace

MIMIC_PLUGIN("poses_csv", "Pose CSV sink") { registrar.add_stage<PosesCsv>(); }
