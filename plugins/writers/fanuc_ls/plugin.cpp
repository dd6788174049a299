// fanuc_ls: MotionPlan -> Fanuc TP programs as ASCII .ls (issue 5 point 7, thesis §4.4.3).
#include <mimic/packets/motion_plan.hpp>
#include <mimic/packets/robot_program.hpp>
#include <mimic/plugin.hpp>
#include <mimic/robot_cell.hpp>

#include "fanuc_ls.hpp"

namespace {

class FanucLs : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("fanuc_ls")
        .doc(
            "Fanuc TP program (.ls): /PROG /ATTR /MN /POS /END, L P[n] mm/sec FINE|CNT, DO[n], "
            "WAIT (thesis §4.4.3)");
    s.input<mimic::MotionPlan>("plan");
    s.output<mimic::RobotProgram>("program");
    s.string("name", "").doc("program name (A-Z, 0-9, _); empty: the plan's name");
    s.integer("name_length", 8).range(4, 36).unit("characters").doc("longest program name");
    s.integer("max_lines", 9999)
        .range(10, 99999)
        .unit("lines")
        .doc("/MN lines per program; a longer one is split into parts CALLed in order");
    s.integer("user_frame", 1).range(1, 9).doc("UFRAME_NUM when the plan is in the user frame");
    s.integer("tool", 1).range(1, 10).doc("UTOOL_NUM");
    s.real("cnt_per_mm", 1.0)
        .range(0.01, 100)
        .unit("1/mm")
        .doc("CNT level per mm of wanted blending (CNT is a smoothing level, not a distance)");
    s.real("max_speed_mm_s", 2000).range(1, 10000).unit("mm/s").doc("fastest linear move");
    s.string("config", "N U T, 0, 0, 0").doc("CONFIG of every position");
    s.string("date", "").doc("YY-MM-DD for /ATTR; empty: today (UTC)");
    s.resource("robot", "robot").doc("TCP speed limit");
  }
  explicit FanucLs(const mimic::StageContext& ctx) {
    o_.name = ctx.params.string("name");
    o_.name_length = int(ctx.params.integer("name_length"));
    o_.max_lines = int(ctx.params.integer("max_lines"));
    o_.user_frame = int(ctx.params.integer("user_frame"));
    o_.tool = int(ctx.params.integer("tool"));
    o_.cnt_per_mm = ctx.params.real("cnt_per_mm");
    o_.max_speed_mm_s = ctx.params.real("max_speed_mm_s");
    o_.config = ctx.params.string("config");
    o_.date = ctx.params.string("date");
    robot_ = ctx.resource<mimic::RobotCell>("robot");
  }
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    mimic::MotionPlan plan = in.packet.get<mimic::MotionPlan>();
    plan.max_tcp_speed_mm_s = std::min(plan.max_tcp_speed_mm_s, robot_->max_tcp_speed_mm_s);
    auto prog = mimic::fanuc::write(plan, o_);
    for (const auto& n : prog.notes) out.warn(n);
    out.emit("program", mimic::Packet::make(std::move(prog), in.packet.frame(), in.packet.t_s()));
  }

 private:
  mimic::fanuc::Options o_;
  std::shared_ptr<const mimic::RobotCell> robot_;
};

}  // namespace

MIMIC_PLUGIN("fanuc_ls", "Fanuc .ls program writer") { registrar.add_stage<FanucLs>(); }
