// calibration_grid_plan: the calibration grid program as a motion plan for any robot writer, and
// the grid it visits (written beside the program as grid.csv by program_files).
#include <cstdio>
#include <mimic/calibration_grid_plan/grid_plan.hpp>
#include <mimic/packets/calibration_grid.hpp>
#include <mimic/packets/motion_plan.hpp>
#include <mimic/plugin.hpp>
#include <mimic/robot_cell.hpp>
#include <optional>

namespace {

class CalibrationGridPlan : public mimic::Source {
 public:
  using Options = mimic::calibration_grid_plan::GridProgramOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("calibration_grid_plan")
        .doc(
            "the calibration grid program (thesis §4.2, §5.2.1): stops at every node of a grid "
            "over the workspace, waits, pulses the LED output; emits the motion plan and the grid");
    s.output<mimic::MotionPlan>("plan");
    s.output<mimic::CalibrationGrid>("grid");
    s.bind("spacing_mm", &Options::spacing_mm)
        .unit("mm")
        .range(1, 10000)
        .doc("distance between neighbouring nodes");
    s.bind("box_min_mm", &Options::box_min_mm)
        .unit("mm")
        .doc("grid box corner [x, y, z], base frame; unset: the robot's workspace_min_mm");
    s.bind("box_max_mm", &Options::box_max_mm)
        .unit("mm")
        .doc("grid box corner [x, y, z], base frame; unset: the robot's workspace_max_mm");
    s.bind("led_output", &Options::led_output)
        .range(0, 4096)
        .doc("robot digital output of the LED; unset: the output the robot maps led_signal to");
    s.bind("led_signal", &Options::led_signal)
        .doc("the LED's signal name in the robot resource's outputs (e.g. led=1)");
    s.bind("speed_mm_s", &Options::speed_mm_s)
        .unit("mm/s")
        .range(0.1, 20000)
        .doc("TCP speed between nodes (at most the robot's max_tcp_speed_mm_s)");
    s.bind("dwell_s", &Options::dwell_s)
        .unit("s")
        .range(0, 600)
        .doc("wait at each node before the pulse, for the arm to settle");
    s.bind("pulse_s", &Options::pulse_s)
        .unit("s")
        .range(0.01, 600)
        .doc("LED on time at each node: the cameras capture while it is lit");
    s.bind("orientation_wxyz", &Options::orientation_wxyz)
        .doc("TCP orientation at every node, base frame, unit quaternion [w, x, y, z]");
    s.bind("name", &Options::name).doc("program name (before each language's naming rules)");
    s.resource("robot", "robot").doc("workspace (the default grid box), envelope, speed, outputs");
  }

  CalibrationGridPlan(const mimic::StageContext& ctx, const Options& o) {
    const auto robot = ctx.resource<mimic::RobotCell>("robot");
    grid_.nodes = mimic::calibration_grid_plan::program_nodes(o, *robot);
    plan_ = mimic::calibration_grid_plan::grid_program(grid_.nodes, o, *robot);
  }

  bool produce(mimic::Emitter& out) override {
    std::fprintf(stderr, "calibration_grid_plan: %zu nodes, %zu plan steps\n", grid_.nodes.size(),
                 plan_.steps.size());
    out.emit("grid", mimic::Packet::make(grid_));
    out.emit("plan", mimic::Packet::make(plan_));
    return false;
  }

 private:
  mimic::CalibrationGrid grid_;
  mimic::MotionPlan plan_;
};

}  // namespace

MIMIC_PLUGIN("calibration_grid_plan", "calibration grid program") {
  registrar.add_stage<CalibrationGridPlan>();
}
