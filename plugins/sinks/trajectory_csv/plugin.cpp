// `trajectory_csv`: writes a trajectory as CSV — the pose CSV's columns plus speed_mm_s (and the
// sample source), see mimic/trajectory_io.hpp.
#include <mimic/plugin.hpp>
#include <mimic/trajectory_io.hpp>

namespace {

struct TrajectoryCsvOptions {
  std::string path;
};

class TrajectoryCsv : public mimic::Stage {
 public:
  using Options = TrajectoryCsvOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("trajectory_csv")
        .doc("writes a trajectory: frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px,speed_mm_s,source");
    s.input<mimic::Trajectory>("trajectory");
    s.bind_path("path", &Options::path)
        .output()
        .required()
        .doc("output file (its folder is created)");
  }
  TrajectoryCsv(const mimic::StageContext&, const Options& o) : path_(o.path) {}
  void process(const mimic::Input& in, mimic::Emitter&) override {
    mimic::write_text_file(path_, mimic::format_trajectory_csv(in.packet.get<mimic::Trajectory>()));
  }

 private:
  std::string path_;
};

}  // namespace

MIMIC_PLUGIN("trajectory_csv", "trajectory CSV sink") { registrar.add_stage<TrajectoryCsv>(); }
