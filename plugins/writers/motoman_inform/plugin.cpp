// motoman_inform: MotionPlan -> MOTOMAN INFORM .JBI jobs (thesis §4.4.3).
#include <mimic/motoman_inform/motoman_inform.hpp>
#include <mimic/plugin.hpp>
#include <mimic/program_writer.hpp>

namespace {

class MotomanInform : public mimic::ProgramWriterStage {
 public:
  using Options = mimic::motoman::Options;
  static void declare(mimic::StageSpec& s) {
    s.name("motoman_inform")
        .doc(
            "MOTOMAN INFORM jobs (.JBI, CRLF): cartesian MOVL with V= and PL=, DOUT, TIMER; "
            "split into numbered jobs plus a main job when too long (thesis §4.4.3)");
    s.input<mimic::MotionPlan>("plan");
    s.output<mimic::RobotProgram>("program");
    s.bind("name", &Options::name).doc("job name (A-Z, 0-9, _); empty: the plan's name");
    s.bind("name_length", &Options::name_length)
        .range(4, 32)
        .unit("characters")
        .doc("longest job name the controller takes: NX100 8, DX100/DX200/YRC1000 32");
    s.bind("max_lines", &Options::max_lines)
        .range(40, 100000)
        .unit("lines")
        .doc("lines per job file; a longer program becomes NAME_01, NAME_02, ... called by NAME");
    s.bind("tool", &Options::tool).range(0, 63).doc("tool number (///TOOL)");
    s.bind("user_frame", &Options::user_frame)
        .range(1, 63)
        .doc("user frame number (///USER) when the plan is in the user frame");
    s.bind("rconf", &Options::rconf)
        .doc(
            "///RCONF flags: flip(0)/no-flip(1), upper(0)/lower(1) arm, front(0)/rear(1), "
            "R>=180, T>=180, S>=180; padded with 0 to 24 fields");
    s.bind("date", &Options::date).doc("///DATE as YYYY/MM/DD HH:MM; empty: now (UTC)");
    s.bind("comment", &Options::comment).doc("///COMM (cut to 32 characters)");
    s.resource("robot", "robot").doc("PL level sizes (pl_mm) and the TCP speed limit");
  }
  // A bad rconf fails here, when the pipeline starts, not when the first plan arrives.
  MotomanInform(const mimic::StageContext& ctx, const Options& o) : ProgramWriterStage(ctx), o_(o) {
    mimic::motoman::parse_rconf(o_.rconf);
    o_.pl_mm = robot().pl_mm;
  }

 private:
  mimic::RobotProgram write(const mimic::MotionPlan& plan) const override {
    return mimic::motoman::write(plan, o_);
  }
  Options o_;
};

}  // namespace

MIMIC_PLUGIN("motoman_inform", "MOTOMAN INFORM job writer") {
  registrar.add_stage<MotomanInform>();
}
