// The calibration grid program (thesis §4.2, Fig. 4.1; §5.2.1): the robot carries a single LED
// through the nodes of a grid over its workspace; at each node it stops exactly (no blending, so
// the position it reports is the node), waits for the arm to settle, lights the LED for the
// cameras and switches it off before moving on. The result is a robot-independent MotionPlan that
// every writer turns into its own language.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "mimic/calibration_grid.hpp"
#include "mimic/packets/motion_plan.hpp"
#include "mimic/robot_cell.hpp"

namespace mimic::calibration_grid_plan {

struct GridProgramSettings {
  int led_output = 1;              // robot digital output that lights the LED
  std::string led_signal = "led";  // its name, for comments
  double speed_mm_s = 250.0;       // TCP speed between nodes
  double dwell_s = 0.5;            // wait at each node before the pulse: the arm settles
  double pulse_s = 0.2;            // LED on time: the cameras expose while it is lit
  // TCP orientation at every node, base frame; the default points the tool down (180 deg about x)
  Eigen::Quaterniond orientation{0, 1, 0, 0};
  std::string name = "GRIDCAL";
};

// Per node, in the order given: a linear move with blend 0 (a fine/stop point), a wait of
// dwell_s, LED on, a wait of pulse_s, LED off. Throws std::runtime_error when there are no
// nodes, a node lies outside the robot's envelope (naming the node), the speed exceeds the
// robot's limit, or a time or the orientation is not valid.
MotionPlan grid_program(const std::vector<GridNode>& nodes, const GridProgramSettings& settings,
                        const RobotCell& robot);

}  // namespace mimic::calibration_grid_plan
