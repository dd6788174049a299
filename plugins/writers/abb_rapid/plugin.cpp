// abb_rapid: MotionPlan -> ABB RAPID module(s) (issue 5 point 7, thesis §4.4.3).
#include <mimic/packets/motion_plan.hpp>
#include <mimic/packets/robot_program.hpp>
#include <mimic/plugin.hpp>
#include <mimic/robot_cell.hpp>

#include "abb_rapid.hpp"

namespace {

class AbbRapid : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("abb_rapid")
        .doc(
            "ABB RAPID module (.mod): robtargets with quaternions, MoveL with speeddata and "
            "zonedata, SetDO, WaitTime (thesis §4.4.3)");
    s.input<mimic::MotionPlan>("plan");
    s.output<mimic::RobotProgram>("program");
    s.string("name", "").doc("module name; empty: the plan's name");
    s.integer("max_lines", 5000)
        .range(40, 1000000)
        .unit("lines")
        .doc("lines per module; a longer program is split into part modules called by main()");
    s.string("tool", "tool0").doc("tooldata of the TCP");
    s.string("wobj", "wobj0").doc("wobjdata the targets are in (the user frame's, if any)");
    s.string("signal_prefix", "DO_").doc("robot output n is the digital signal <prefix>n");
    s.resource("robot", "robot").doc("TCP speed limit");
  }
  explicit AbbRapid(const mimic::StageContext& ctx) {
    o_.name = ctx.params.string("name");
    o_.max_lines = int(ctx.params.integer("max_lines"));
    o_.tool = ctx.params.string("tool");
    o_.wobj = ctx.params.string("wobj");
    o_.signal_prefix = ctx.params.string("signal_prefix");
    robot_ = ctx.resource<mimic::RobotCell>("robot");
  }
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    mimic::MotionPlan plan = in.packet.get<mimic::MotionPlan>();
    plan.max_tcp_speed_mm_s = std::min(plan.max_tcp_speed_mm_s, robot_->max_tcp_speed_mm_s);
    auto prog = mimic::abb::write(plan, o_);
    for (const auto& n : prog.notes) out.warn(n);
    out.emit("program", mimic::Packet::make(std::move(prog), in.packet.frame(), in.packet.t_s()));
  }

 private:
  mimic::abb::Options o_;
  std::shared_ptr<const mimic::RobotCell> robot_;
};

}  // namespace

MIMIC_PLUGIN("abb_rapid", "ABB RAPID module writer") { registrar.add_stage<AbbRapid>(); }
