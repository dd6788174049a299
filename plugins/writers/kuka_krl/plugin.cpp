// kuka_krl: MotionPlan -> KUKA KRL .src/.dat (thesis §4.4.3).
#include <mimic/kuka_krl/kuka_krl.hpp>
#include <mimic/plugin.hpp>
#include <mimic/program_writer.hpp>

namespace {

class KukaKrl : public mimic::ProgramWriterStage {
 public:
  using Options = mimic::kuka::Options;
  static void declare(mimic::StageSpec& s) {
    s.name("kuka_krl")
        .doc(
            "KUKA KRL program (.src + .dat): LIN to FRAME targets, $VEL.CP in m/s, $APO.CDIS "
            "with C_DIS, $OUT[n], WAIT SEC (thesis §4.4.3)");
    s.input<mimic::MotionPlan>("plan");
    s.output<mimic::RobotProgram>("program");
    s.bind("name", &Options::name)
        .doc("program name (at most 24 characters); empty: the plan's name");
    s.bind("max_lines", &Options::max_lines)
        .range(40, 1000000)
        .unit("lines")
        .doc("lines per .src; a longer program is split into part programs called in order");
    s.bind("tool", &Options::tool).range(1, 16).doc("$TOOL = TOOL_DATA[tool]");
    s.bind("base", &Options::base)
        .range(1, 32)
        .doc("$BASE = BASE_DATA[base] when the plan is in the user frame");
    s.resource("robot", "robot").doc("TCP speed limit");
  }
  KukaKrl(const mimic::StageContext& ctx, const Options& o) : ProgramWriterStage(ctx), o_(o) {}

 private:
  mimic::RobotProgram write(const mimic::MotionPlan& plan) const override {
    return mimic::kuka::write(plan, o_);
  }
  Options o_;
};

}  // namespace

MIMIC_PLUGIN("kuka_krl", "KUKA KRL program writer") { registrar.add_stage<KukaKrl>(); }
