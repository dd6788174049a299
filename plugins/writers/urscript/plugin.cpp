// urscript: MotionPlan -> Universal Robots URScript (issue 5 point 7, thesis §4.4.3).
#include <mimic/packets/motion_plan.hpp>
#include <mimic/packets/robot_program.hpp>
#include <mimic/plugin.hpp>
#include <mimic/robot_cell.hpp>

#include "urscript.hpp"

namespace {

class UrScript : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("urscript")
        .doc(
            "Universal Robots URScript (.script): movel(p[...], a, v, r) in metres and "
            "axis-angle radians, set_standard_digital_out, sleep (thesis §4.4.3)");
    s.input<mimic::MotionPlan>("plan");
    s.output<mimic::RobotProgram>("program");
    s.string("name", "").doc("program (function) name; empty: the plan's name");
    s.real("accel_m_s2", 1.2).range(0.01, 20).unit("m/s^2").doc("tool acceleration of every movel");
    s.real("blend_fraction", 0.4)
        .range(0, 0.5)
        .doc("blend radius at most this fraction of the shorter neighbouring move");
    s.resource("robot", "robot").doc("TCP speed limit");
  }
  explicit UrScript(const mimic::StageContext& ctx) {
    o_.name = ctx.params.string("name");
    o_.accel_m_s2 = ctx.params.real("accel_m_s2");
    o_.blend_fraction = ctx.params.real("blend_fraction");
    robot_ = ctx.resource<mimic::RobotCell>("robot");
  }
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    mimic::MotionPlan plan = in.packet.get<mimic::MotionPlan>();
    plan.max_tcp_speed_mm_s = std::min(plan.max_tcp_speed_mm_s, robot_->max_tcp_speed_mm_s);
    auto prog = mimic::ur::write(plan, o_);
    for (const auto& n : prog.notes) out.warn(n);
    out.emit("program", mimic::Packet::make(std::move(prog), in.packet.frame(), in.packet.t_s()));
  }

 private:
  mimic::ur::Options o_;
  std::shared_ptr<const mimic::RobotCell> robot_;
};

}  // namespace

MIMIC_PLUGIN("urscript", "Universal Robots URScript writer") { registrar.add_stage<UrScript>(); }
