// kuka_krl: MotionPlan -> KUKA KRL .src/.dat (issue 5 point 7, thesis §4.4.3).
#include <mimic/packets/motion_plan.hpp>
#include <mimic/packets/robot_program.hpp>
#include <mimic/plugin.hpp>
#include <mimic/robot_cell.hpp>

#include "kuka_krl.hpp"

namespace {

class KukaKrl : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("kuka_krl")
        .doc(
            "KUKA KRL program (.src + .dat): LIN to FRAME targets, $VEL.CP in m/s, $APO.CDIS "
            "with C_DIS, $OUT[n], WAIT SEC (thesis §4.4.3)");
    s.input<mimic::MotionPlan>("plan");
    s.output<mimic::RobotProgram>("program");
    s.string("name", "").doc("program name (at most 24 characters); empty: the plan's name");
    s.integer("max_lines", 1400)
        .range(40, 1000000)
        .unit("lines")
        .doc("lines per .src; a longer program is split into part programs called in order");
    s.integer("tool", 1).range(1, 16).doc("$TOOL = TOOL_DATA[tool]");
    s.integer("base", 1).range(1, 32).doc(
        "$BASE = BASE_DATA[base] when the plan is in the user frame");
    s.resource("robot", "robot").doc("TCP speed limit");
  }
  explicit KukaKrl(const mimic::StageContext& ctx) {
    o_.name = ctx.params.string("name");
    o_.max_lines = int(ctx.params.integer("max_lines"));
    o_.tool = int(ctx.params.integer("tool"));
    o_.base = int(ctx.params.integer("base"));
    robot_ = ctx.resource<mimic::RobotCell>("robot");
  }
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    mimic::MotionPlan plan = in.packet.get<mimic::MotionPlan>();
    plan.max_tcp_speed_mm_s = std::min(plan.max_tcp_speed_mm_s, robot_->max_tcp_speed_mm_s);
    auto prog = mimic::kuka::write(plan, o_);
    for (const auto& n : prog.notes) out.warn(n);
    out.emit("program", mimic::Packet::make(std::move(prog), in.packet.frame(), in.packet.t_s()));
  }

 private:
  mimic::kuka::Options o_;
  std::shared_ptr<const mimic::RobotCell> robot_;
};

}  // namespace

MIMIC_PLUGIN("kuka_krl", "KUKA KRL program writer") { registrar.add_stage<KukaKrl>(); }
