// `synthetic_spray_path`: a spray demonstration with tracking noise and lost poses (see
// spray_path.hpp), as a pose stream and an I/O stream. Stand-in for synthetic_rig + pose stages.
#include <mimic/plugin.hpp>

#include "spray_path.hpp"

namespace {

class SyntheticSprayPath : public mimic::Source {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("synthetic_spray_path")
        .doc(
            "synthetic spray-painting demonstration (thesis §5.2.4): noisy poses and "
            "spray/turntable "
            "I/O events, with known ground truth");
    s.output<mimic::MarkerPose>("poses");
    s.output<mimic::IoEvent>("io");
    s.real("rate_hz", 25).unit("Hz").range(1, 1000).doc("tracking rate");
    s.integer("passes", 4).range(1, 1000).doc("passes over the tray, turntable turned in between");
    s.real("noise_mm", 1.0)
        .unit("mm")
        .range(0, 100)
        .doc("position noise scale (x,y 0.7, z 1.2 at 1)");
    s.real("noise_deg", 0.6).unit("deg").range(0, 45).doc("orientation noise per axis");
    s.real("dropout", 0.02).range(0, 1).doc("probability of a lost pose");
    s.integer("seed", 1).doc("random seed");
  }
  explicit SyntheticSprayPath(const mimic::StageContext& ctx) {
    scenario_.rate_hz = ctx.params.real("rate_hz");
    scenario_.passes = int(ctx.params.integer("passes"));
    scenario_.noise_mm = Eigen::Vector3d(0.7, 0.7, 1.2) * ctx.params.real("noise_mm");
    scenario_.noise_deg = ctx.params.real("noise_deg");
    scenario_.dropout = ctx.params.real("dropout");
    scenario_.seed = uint64_t(ctx.params.integer("seed"));
  }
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
  mimic::synthetic::SprayScenario scenario_;
  std::vector<mimic::MarkerPose> poses_;
  size_t next_ = 0;
  bool started_ = false;
};

}  // namespace

MIMIC_PLUGIN("synthetic_spray_path", "synthetic spray demonstration with ground truth") {
  registrar.add_stage<SyntheticSprayPath>();
}
