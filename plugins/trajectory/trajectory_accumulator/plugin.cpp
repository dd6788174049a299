// `trajectory_accumulator`: at end of stream the pose stream becomes one Trajectory, with the
// I/O events merged by time (thesis Fig. 4.16).
#include <mimic/plugin.hpp>
#include <mimic/trajectory_accumulator/assemble.hpp>

namespace {

class TrajectoryAccumulator : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("trajectory_accumulator")
        .doc(
            "collects the pose stream and the I/O events into one trajectory at end of stream "
            "(thesis §4.4, Fig. 4.16)");
    s.input<mimic::MarkerPose>("poses", "tracked marker poses, in time order");
    s.optional_input<mimic::IoEvent>("io", "I/O changes (spray trigger, turntable, ...)");
    s.output<mimic::Trajectory>("trajectory", "one piece of tracked samples plus the I/O list");
  }
  explicit TrajectoryAccumulator(const mimic::StageContext&) {}
  void process(const mimic::Input& in, mimic::Emitter&) override {
    if (in.packet.holds<mimic::MarkerPose>())
      poses_.push_back(in.packet.get<mimic::MarkerPose>());
    else
      io_.push_back(in.packet.get<mimic::IoEvent>());
  }
  void finish(mimic::Emitter& out) override {
    std::vector<std::string> warnings;
    auto tr = mimic::trajectory::assemble_trajectory(poses_, std::move(io_), warnings);
    for (const auto& w : warnings) out.warn(w);
    const double t0 = tr.pieces.front().front().t_s;
    out.emit("trajectory", mimic::Packet::make(std::move(tr), -1, t0));
  }

 private:
  std::vector<mimic::MarkerPose> poses_;
  std::vector<mimic::IoEvent> io_;
};

}  // namespace

MIMIC_PLUGIN("trajectory_accumulator", "pose stream + I/O events -> one trajectory") {
  registrar.add_stage<TrajectoryAccumulator>();
}
