// `segmenter`: trajectory -> MotionPlan (issue 5 points 5, 6, 8; thesis §4.4.2-4.4.3).
#include <mimic/plugin.hpp>

#include "segment.hpp"

namespace {

using namespace mimic::trajectory;

class Segmenter : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("segmenter")
        .doc(
            "splits the path at I/O changes and stops, makes free-hand or line moves with the "
            "demonstrated speeds, tolerance compensation (eq. 4.37) and the robot's safety "
            "envelope (thesis §4.4.2-4.4.3)");
    s.input<mimic::Trajectory>("trajectory", "the smoothed trajectory");
    s.output<mimic::MotionPlan>("plan", "robot-independent program for the writers");
    s.resource("robot", "robot").doc("workspace, speed limit, tool, user frame, I/O mapping");
    s.choice("mode", "free_hand", {"free_hand", "lines"})
        .doc("free_hand: every sample a linear move; lines: recursive 4D line fitting");
    s.real("v_stop_mm_s", 20).unit("mm/s").range(0, 1000).doc("slower than this is still");
    s.real("min_stop_s", 0.4).unit("s").range(0, 3600).doc("shortest stillness that is a stop");
    s.real("line_tolerance_mm", 2.0)
        .unit("mm")
        .range(0.001, 1000)
        .doc("lines: largest orthogonal distance of a sample to its line (4D)");
    s.real("time_scale_mm_per_s", 0)
        .unit("mm/s")
        .range(0, 100000)
        .doc("lines: the time axis is t * this; 0 = the segment's mean speed");
    s.real("tolerance_mm", 2.0)
        .unit("mm")
        .range(0, 500)
        .doc("blending tolerance; compensation points M', M'' (eq. 4.37) where the path turns");
    s.real("compensation_angle_deg", 20)
        .unit("deg")
        .range(0, 180)
        .doc("compensate only turns sharper than this");
    s.real("min_move_mm", 0.5).unit("mm").range(0, 100).doc("free_hand: shorter moves are merged");
    s.real("approach_speed_mm_s", 100)
        .unit("mm/s")
        .range(0.1, 10000)
        .doc("speed of the move to the first point");
    s.real("min_speed_mm_s", 1.0).unit("mm/s").range(0.01, 1000).doc("slower moves are raised");
    s.choice("speed", "timestamps", {"timestamps", "carried"})
        .doc("timestamps: |move| / its demonstration time; carried: each sample's speed (thesis)");
    s.string("name", "MIMIC").doc("program name (each writer applies its language's rules)");
  }
  explicit Segmenter(const mimic::StageContext& ctx)
      : robot_(ctx.resource<mimic::RobotCell>("robot")) {
    const auto& p = ctx.params;
    opt_.mode = p.string("mode") == "lines" ? SegmentMode::lines : SegmentMode::free_hand;
    opt_.v_stop_mm_s = p.real("v_stop_mm_s");
    opt_.min_stop_s = p.real("min_stop_s");
    opt_.line_tolerance_mm = p.real("line_tolerance_mm");
    opt_.time_scale_mm_per_s = p.real("time_scale_mm_per_s");
    opt_.tolerance_mm = p.real("tolerance_mm");
    opt_.compensation_angle_deg = p.real("compensation_angle_deg");
    opt_.min_move_mm = p.real("min_move_mm");
    opt_.approach_speed_mm_s = p.real("approach_speed_mm_s");
    opt_.min_speed_mm_s = p.real("min_speed_mm_s");
    opt_.speed = p.string("speed") == "carried" ? SpeedSource::carried : SpeedSource::timestamps;
    opt_.name = p.string("name");
  }
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    SegmentReport rep;
    auto plan = segment_trajectory(in.packet.get<mimic::Trajectory>(), *robot_, opt_, rep);
    for (const auto& w : rep.warnings) out.warn(w);
    if (rep.clipped_positions)
      out.warn(std::to_string(rep.clipped_positions) +
               " samples or targets clipped to the robot envelope (envelope: clip)");
    if (rep.clipped_speeds)
      out.warn(std::to_string(rep.clipped_speeds) +
               " moves slowed to max_tcp_speed_mm_s (envelope: clip)");
    if (rep.raised_speeds)
      out.warn(std::to_string(rep.raised_speeds) + " moves raised to min_speed_mm_s");
    out.emit("plan", mimic::Packet::make(std::move(plan), in.packet.frame(), in.packet.t_s()));
  }

 private:
  std::shared_ptr<const mimic::RobotCell> robot_;
  SegmentOptions opt_;
};

}  // namespace

MIMIC_PLUGIN("segmenter", "trajectory -> motion plan: I/O, stops, free-hand or lines, envelope") {
  registrar.add_stage<Segmenter>();
}
