// The calibration grid program (thesis §4.2, Fig. 4.1; §5.2.1): the robot carries a single LED
// through the nodes of a grid over its workspace; at each node it stops exactly (no blending, so
// the position it reports is the node), waits for the arm to settle, lights the LED for the
// cameras and switches it off before moving on. The result is a robot-independent MotionPlan that
// every writer turns into its own language.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "mimic/calibration_grid.hpp"
#include "mimic/packets/motion_plan.hpp"
#include "mimic/robot_cell.hpp"

namespace mimic::calibration_grid_plan {

// The program's parameters (the `calibration_grid_plan` stage binds its parameters to these
// members; the initialisers are the defaults).
struct GridProgramOptions {
  double spacing_mm = 100.0;                         // between neighbouring nodes
  std::optional<std::vector<double>> box_min_mm;     // grid box corner [x, y, z]; unset: the
  std::optional<std::vector<double>> box_max_mm;     // robot's workspace corner
  std::optional<int> led_output;                     // unset: the robot's output for led_signal
  std::string led_signal = "led";                    // the LED's signal in the robot's outputs
  double speed_mm_s = 250.0;                         // TCP speed between nodes
  double dwell_s = 0.5;                              // wait at each node before the pulse
  double pulse_s = 0.2;                              // LED on time: the cameras expose meanwhile
  std::vector<double> orientation_wxyz{0, 1, 0, 0};  // TCP at every node: the tool points down
  std::string name = "GRIDCAL";                      // program name
};

// The nodes of the grid box (the robot's workspace unless box_min_mm/box_max_mm say otherwise)
// at spacing_mm, in visiting order (mimic::grid_nodes). Throws on a malformed corner.
std::vector<GridNode> program_nodes(const GridProgramOptions& options, const RobotCell& robot);

// Per node, in the order given: a linear move with blend 0 (a fine/stop point), a wait of
// dwell_s (none when 0), LED on, a wait of pulse_s, LED off. Throws std::runtime_error when there
// are no nodes, a node lies outside the robot's envelope (naming the node), the speed exceeds
// the robot's limit, the LED signal is not mapped, or a time or the orientation is not valid.
MotionPlan grid_program(const std::vector<GridNode>& nodes, const GridProgramOptions& options,
                        const RobotCell& robot);

}  // namespace mimic::calibration_grid_plan
