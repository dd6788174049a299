// fanuc_ls: MotionPlan -> Fanuc TP programs as ASCII .ls (thesis §4.4.3).
#include <mimic/fanuc_ls/fanuc_ls.hpp>
#include <mimic/plugin.hpp>
#include <mimic/program_writer.hpp>

namespace {

class FanucLs : public mimic::ProgramWriterStage {
 public:
  using Options = mimic::fanuc::Options;
  static void declare(mimic::StageSpec& s) {
    s.name("fanuc_ls")
        .doc(
            "Fanuc TP program (.ls): /PROG /ATTR /MN /POS /END, L P[n] mm/sec FINE|CNT, DO[n], "
            "WAIT (thesis §4.4.3)");
    s.input<mimic::MotionPlan>("plan");
    s.output<mimic::RobotProgram>("program");
    s.bind("name", &Options::name).doc("program name (A-Z, 0-9, _); empty: the plan's name");
    s.bind("name_length", &Options::name_length)
        .range(4, 36)
        .unit("characters")
        .doc("longest program name");
    s.bind("max_lines", &Options::max_lines)
        .range(10, 99999)
        .unit("lines")
        .doc("/MN lines per program; a longer one is split into parts CALLed in order");
    s.bind("user_frame", &Options::user_frame)
        .range(1, 9)
        .doc("UFRAME_NUM when the plan is in the user frame");
    s.bind("tool", &Options::tool).range(1, 10).doc("UTOOL_NUM");
    s.bind("cnt_per_mm", &Options::cnt_per_mm)
        .range(0.01, 100)
        .unit("1/mm")
        .doc("CNT level per mm of wanted blending (CNT is a smoothing level, not a distance)");
    s.bind("max_speed_mm_s", &Options::max_speed_mm_s)
        .range(1, 10000)
        .unit("mm/s")
        .doc("fastest linear move");
    s.bind("config", &Options::config).doc("CONFIG of every position");
    s.bind("date", &Options::date).doc("YY-MM-DD for /ATTR; empty: today (UTC)");
    s.resource("robot", "robot").doc("TCP speed limit");
  }
  FanucLs(const mimic::StageContext& ctx, const Options& o) : ProgramWriterStage(ctx), o_(o) {}

 private:
  mimic::RobotProgram write(const mimic::MotionPlan& plan) const override {
    return mimic::fanuc::write(plan, o_);
  }
  Options o_;
};

}  // namespace

MIMIC_PLUGIN("fanuc_ls", "Fanuc .ls program writer") { registrar.add_stage<FanucLs>(); }
