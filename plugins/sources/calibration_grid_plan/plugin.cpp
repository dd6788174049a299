// calibration_grid_plan: the calibration grid program as a motion plan for any robot writer, and
// the grid it visits (written beside the program as grid.csv by program_files).
#include <mimic/calibration_grid_plan/grid_plan.hpp>
#include <mimic/packets/calibration_grid.hpp>
#include <mimic/packets/motion_plan.hpp>
#include <mimic/plugin.hpp>
#include <mimic/robot_cell.hpp>
#include <optional>

namespace {

struct GridPlanOptions {
  double spacing_mm = 100.0;
  std::optional<std::vector<double>> box_min_mm, box_max_mm;
  std::optional<int> led_output;
  std::string led_signal = "led";
  double speed_mm_s = 250.0;
  double dwell_s = 0.5;
  double pulse_s = 0.2;
  std::vector<double> orientation_wxyz{0, 1, 0, 0};
  std::string name = "GRIDCAL";
};

Eigen::Vector3d corner(const std::optional<std::vector<double>>& v, const Eigen::Vector3d& def,
                       const char* name) {
  if (!v) return def;
  if (v->size() != 3)
    throw std::runtime_error(std::string("calibration_grid_plan: ") + name +
                             " needs 3 numbers [x, y, z] in mm, got " + std::to_string(v->size()));
  return {(*v)[0], (*v)[1], (*v)[2]};
}

class CalibrationGridPlan : public mimic::Source {
 public:
  using Options = GridPlanOptions;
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
    namespace cgp = mimic::calibration_grid_plan;
    cgp::GridProgramSettings s;
    s.led_signal = o.led_signal;
    if (o.led_output) {
      s.led_output = *o.led_output;
    } else {
      s.led_output = robot->output_for(o.led_signal);
      if (s.led_output < 0)
        throw std::runtime_error("calibration_grid_plan: robot '" + robot->name +
                                 "' maps no output to signal '" + o.led_signal + "'; add '" +
                                 o.led_signal + "=N' to its outputs or set led_output");
    }
    s.speed_mm_s = o.speed_mm_s;
    s.dwell_s = o.dwell_s;
    s.pulse_s = o.pulse_s;
    s.name = o.name;
    if (o.orientation_wxyz.size() != 4)
      throw std::runtime_error(
          "calibration_grid_plan: orientation_wxyz needs 4 numbers [w, x, y, z], got " +
          std::to_string(o.orientation_wxyz.size()));
    const auto& q = o.orientation_wxyz;
    s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    const Eigen::Vector3d lo = corner(o.box_min_mm, robot->workspace_min_mm, "box_min_mm");
    const Eigen::Vector3d hi = corner(o.box_max_mm, robot->workspace_max_mm, "box_max_mm");
    grid_.nodes = mimic::grid_nodes(lo, hi, o.spacing_mm);
    plan_ = cgp::grid_program(grid_.nodes, s, *robot);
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
