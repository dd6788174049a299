// abb_rapid: MotionPlan -> ABB RAPID module(s) (thesis §4.4.3).
#include <mimic/abb_rapid/abb_rapid.hpp>
#include <mimic/plugin.hpp>
#include <mimic/program_writer.hpp>

namespace {

class AbbRapid : public mimic::ProgramWriterStage {
 public:
  using Options = mimic::abb::Options;
  static void declare(mimic::StageSpec& s) {
    s.name("abb_rapid")
        .doc(
            "ABB RAPID module (.mod): robtargets with quaternions, MoveL with speeddata and "
            "zonedata, SetDO, WaitTime (thesis §4.4.3)");
    s.input<mimic::MotionPlan>("plan");
    s.output<mimic::RobotProgram>("program");
    s.bind("name", &Options::name).doc("module name; empty: the plan's name");
    s.bind("max_lines", &Options::max_lines)
        .range(40, 1000000)
        .unit("lines")
        .doc("lines per module; a longer program is split into part modules called by main()");
    s.bind("tool", &Options::tool).doc("tooldata of the TCP");
    s.bind("wobj", &Options::wobj).doc("wobjdata the targets are in (the user frame's, if any)");
    s.bind("signal_prefix", &Options::signal_prefix)
        .doc("robot output n is the digital signal <prefix>n");
    s.resource("robot", "robot").doc("TCP speed limit");
  }
  AbbRapid(const mimic::StageContext& ctx, const Options& o) : ProgramWriterStage(ctx), o_(o) {}

 private:
  mimic::RobotProgram write(const mimic::MotionPlan& plan) const override {
    return mimic::abb::write(plan, o_);
  }
  Options o_;
};

}  // namespace

MIMIC_PLUGIN("abb_rapid", "ABB RAPID module writer") { registrar.add_stage<AbbRapid>(); }
