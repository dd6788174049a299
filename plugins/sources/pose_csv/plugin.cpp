// `pose_csv`: a recorded pose CSV (frame,t,x,y,z,qw,qx,qy,qz,status,...) as a pose stream. The
// file is read and checked completely before the first pose is emitted.
#include <mimic/plugin.hpp>
#include <mimic/trajectory_io.hpp>

namespace {

struct PoseCsvOptions {
  std::string path;
};

class PoseCsv : public mimic::Source {
 public:
  using Options = PoseCsvOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("pose_csv").doc("reads a pose CSV: frame,t,x,y,z,qw,qx,qy,qz,status,... (mm, s)");
    s.output<mimic::MarkerPose>("poses");
    s.bind_path("path", &Options::path).required().doc("the pose CSV file");
  }
  PoseCsv(const mimic::StageContext&, const Options& o) : path_(o.path) {}
  bool produce(mimic::Emitter& out) override {
    if (!loaded_) {
      poses_ = mimic::read_pose_csv(path_);
      loaded_ = true;
    }
    if (next_ >= poses_.size()) return false;
    const auto& p = poses_[next_++];
    out.emit("poses", mimic::Packet::make(p, p.frame, p.t_s));
    return next_ < poses_.size();
  }

 private:
  std::string path_;
  std::vector<mimic::MarkerPose> poses_;
  size_t next_ = 0;
  bool loaded_ = false;
};

}  // namespace

MIMIC_PLUGIN("pose_csv", "pose CSV file source") { registrar.add_stage<PoseCsv>(); }
