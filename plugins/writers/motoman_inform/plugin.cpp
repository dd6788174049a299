// motoman_inform: MotionPlan -> MOTOMAN INFORM .JBI jobs (issue 5 point 7, thesis §4.4.3).
#include <mimic/packets/motion_plan.hpp>
#include <mimic/packets/robot_program.hpp>
#include <mimic/plugin.hpp>
#include <mimic/robot_cell.hpp>
#include <sstream>

#include "motoman_inform.hpp"

namespace {

std::vector<int> parse_rconf(const std::string& s) {
  std::vector<int> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item != "0" && item != "1")
      throw std::runtime_error("motoman_inform: rconf '" + s +
                               "' must be comma-separated 0/1 flags (flip, lower arm, rear, "
                               "R>=180, T>=180, S>=180, ...), got '" +
                               item + "'");
    v.push_back(item == "1");
  }
  if (v.size() > 24)
    throw std::runtime_error("motoman_inform: rconf has at most 24 fields, got " +
                             std::to_string(v.size()));
  return v;
}

class MotomanInform : public mimic::Stage {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("motoman_inform")
        .doc(
            "MOTOMAN INFORM jobs (.JBI, CRLF): cartesian MOVL with V= and PL=, DOUT, TIMER; "
            "split into numbered jobs plus a main job when too long (thesis §4.4.3)");
    s.input<mimic::MotionPlan>("plan");
    s.output<mimic::RobotProgram>("program");
    s.string("name", "").doc("job name (A-Z, 0-9, _); empty: the plan's name");
    s.integer("name_length", 8)
        .range(4, 32)
        .unit("characters")
        .doc("longest job name the controller takes: NX100 8, DX100/DX200/YRC1000 32");
    s.integer("max_lines", 2000)
        .range(40, 100000)
        .unit("lines")
        .doc("lines per job file; a longer program becomes NAME_01, NAME_02, ... called by NAME");
    s.integer("tool", 0).range(0, 63).doc("tool number (///TOOL)");
    s.integer("user_frame", 1)
        .range(1, 63)
        .doc("user frame number (///USER) when the plan is in the user frame");
    s.string("rconf", "1,0,0,0,0,0")
        .doc(
            "///RCONF flags: flip(0)/no-flip(1), upper(0)/lower(1) arm, front(0)/rear(1), "
            "R>=180, T>=180, S>=180; padded with 0 to 24 fields");
    s.string("date", "").doc("///DATE as YYYY/MM/DD HH:MM; empty: now (UTC)");
    s.string("comment", "mimic").doc("///COMM (cut to 32 characters)");
    s.resource("robot", "robot").doc("PL level sizes (pl_mm) and the TCP speed limit");
  }
  explicit MotomanInform(const mimic::StageContext& ctx) {
    o_.name = ctx.params.string("name");
    o_.name_length = int(ctx.params.integer("name_length"));
    o_.max_lines = int(ctx.params.integer("max_lines"));
    o_.tool = int(ctx.params.integer("tool"));
    o_.user_frame = int(ctx.params.integer("user_frame"));
    o_.rconf = parse_rconf(ctx.params.string("rconf"));
    o_.date = ctx.params.string("date");
    o_.comment = ctx.params.string("comment");
    robot_ = ctx.resource<mimic::RobotCell>("robot");
    o_.pl_mm = robot_->pl_mm;
  }
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    mimic::MotionPlan plan = in.packet.get<mimic::MotionPlan>();
    plan.max_tcp_speed_mm_s = std::min(plan.max_tcp_speed_mm_s, robot_->max_tcp_speed_mm_s);
    auto prog = mimic::motoman::write(plan, o_);
    for (const auto& n : prog.notes) out.warn(n);
    out.emit("program", mimic::Packet::make(std::move(prog), in.packet.frame(), in.packet.t_s()));
  }

 private:
  mimic::motoman::Options o_;
  std::shared_ptr<const mimic::RobotCell> robot_;
};

}  // namespace

MIMIC_PLUGIN("motoman_inform", "MOTOMAN INFORM job writer") {
  registrar.add_stage<MotomanInform>();
}
