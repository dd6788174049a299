// `synthetic_spray_path`: a spray demonstration with tracking noise and lost poses (see
// spray_path.hpp), as a pose stream and an I/O stream, for the offline chain without cameras.
#include <mimic/plugin.hpp>
#include <mimic/synthetic_spray_path/spray_path.hpp>

namespace {

class SyntheticSprayPath : public mimic::Source {
 public:
  using Options = mimic::synthetic::SprayScenario;
  static void declare(mimic::StageSpec& s) {
    s.name("synthetic_spray_path")
        .doc(
            "synthetic spray-painting demonstration (thesis §5.2.4): noisy poses and "
            "spray/turntable "
            "I/O events, with known ground truth");
    s.output<mimic::MarkerPose>("poses");
    s.output<mimic::IoEvent>("io");
    s.bind("rate_hz", &Options::rate_hz).unit("Hz").range(1, 1000).doc("tracking rate");
    s.bind("passes", &Options::passes)
        .range(1, 1000)
        .doc("passes over the tray, turntable turned in between");
    s.bind("noise_mm", &Options::noise_scale)
        .unit("mm")
        .range(0, 100)
        .doc("position noise scale (x,y 0.7, z 1.2 at 1)");
    s.bind("noise_deg", &Options::noise_deg)
        .unit("deg")
        .range(0, 45)
        .doc("orientation noise per axis");
    s.bind("dropout", &Options::dropout).range(0, 1).doc("probability of a lost pose");
    s.bind("seed", &Options::seed).doc("random seed");
  }
  SyntheticSprayPath(const mimic::StageContext&, const Options& o) : scenario_(o) {}
  bool produce(mimic::Emitter& out) override {
    if (!started_) {
      started_ = true;
      poses_ = mimic::synthetic::spray_poses(scenario_);
      for (const auto& e : mimic::synthetic::spray_io(scenario_))
        out.emit("io", mimic::Packet::make(e, -1, e.t_s));
    }
    if (next_ >= poses_.size()) return false;
    const auto& p = poses_[next_++];
    out.emit("poses", mimic::Packet::make(p, p.frame, p.t_s));
    return next_ < poses_.size();
  }

 private:
  Options scenario_;
  std::vector<mimic::MarkerPose> poses_;
  size_t next_ = 0;
  bool started_ = false;
};

}  // namespace

MIMIC_PLUGIN("synthetic_spray_path", "synthetic spray demonstration with ground truth") {
  registrar.add_stage<SyntheticSprayPath>();
}
