#include "mimic/calibration_grid_plan/grid_plan.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mimic/program_text.hpp"

namespace mimic::calibration_grid_plan {
namespace {

void check_settings(const GridProgramSettings& s, const RobotCell& robot) {
  auto fail = [](const std::string& what) {
    throw std::runtime_error("calibration grid program: " + what);
  };
  if (!(s.speed_mm_s > 0) || !std::isfinite(s.speed_mm_s)) fail("speed_mm_s must be > 0");
  if (s.speed_mm_s > robot.max_tcp_speed_mm_s)
    fail("speed " + format_fixed(s.speed_mm_s, 1) + " mm/s exceeds the robot's limit of " +
         format_fixed(robot.max_tcp_speed_mm_s, 1) + " mm/s");
  if (!(s.dwell_s >= 0) || !std::isfinite(s.dwell_s)) fail("dwell_s must be >= 0");
  // A pulse of zero length would never be seen by a camera.
  if (!(s.pulse_s > 0) || !std::isfinite(s.pulse_s)) fail("pulse_s must be > 0");
  if (s.led_output < 0) fail("the LED output number must not be negative");
  const double n = s.orientation.norm();
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3)
    fail("the orientation quaternion has norm " + std::to_string(n) + ", not 1");
}

PlanStep move_to(const GridNode& node, const Eigen::Quaterniond& q, double speed_mm_s) {
  PlanStep st;
  st.kind = PlanStep::Kind::move;
  st.move.position_mm = node.position_mm;
  st.move.orientation = q;
  st.move.speed_mm_s = speed_mm_s;
  st.move.blend_mm = 0.0;  // stop exactly: the robot must be at the node when the LED flashes
  return st;
}

PlanStep set_led(const GridProgramSettings& s, bool on) {
  PlanStep st;
  st.kind = PlanStep::Kind::set_output;
  st.set_output.output = s.led_output;
  st.set_output.on = on;
  st.set_output.signal = s.led_signal;
  return st;
}

PlanStep wait_for(double duration_s) {
  PlanStep st;
  st.kind = PlanStep::Kind::wait;
  st.wait.duration_s = duration_s;
  return st;
}

}  // namespace

MotionPlan grid_program(const std::vector<GridNode>& nodes, const GridProgramSettings& s,
                        const RobotCell& robot) {
  check_settings(s, robot);
  if (nodes.empty()) throw std::runtime_error("calibration grid program: the grid has no node");
  const Eigen::Quaterniond q = s.orientation.normalized();
  MotionPlan plan;
  plan.name = s.name;
  plan.max_tcp_speed_mm_s = robot.max_tcp_speed_mm_s;
  plan.pl_mm = robot.pl_mm;
  plan.steps.reserve(nodes.size() * 5);
  double length_mm = 0.0;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const GridNode& node = nodes[i];
    if (!robot.inside(node.position_mm))
      throw std::runtime_error("calibration grid program: node " + std::to_string(node.frame) +
                               " at (" + format_fixed(node.position_mm.x(), 1) + ", " +
                               format_fixed(node.position_mm.y(), 1) + ", " +
                               format_fixed(node.position_mm.z(), 1) +
                               ") mm is outside the envelope of robot '" + robot.name + "'");
    if (i > 0) length_mm += (node.position_mm - nodes[i - 1].position_mm).norm();
    plan.steps.push_back(move_to(node, q, s.speed_mm_s));
    if (s.dwell_s > 0) plan.steps.push_back(wait_for(s.dwell_s));
    plan.steps.push_back(set_led(s, true));
    plan.steps.push_back(wait_for(s.pulse_s));
    plan.steps.push_back(set_led(s, false));
  }
  // One stop segment: the whole program is stop-and-go, for the timing report.
  PlanSegment seg;
  seg.kind = PlanSegment::Kind::stop;
  seg.first_step = 0;
  seg.end_step = int(plan.steps.size());
  seg.length_mm = length_mm;
  seg.programmed_duration_s =
      length_mm / s.speed_mm_s + double(nodes.size()) * (s.dwell_s + s.pulse_s);
  plan.segments.push_back(seg);
  plan.notes.push_back("calibration grid: " + std::to_string(nodes.size()) +
                       " nodes, LED on output " + std::to_string(s.led_output) + " for " +
                       format_fixed(s.pulse_s, 2) + " s at each");
  return plan;
}

}  // namespace mimic::calibration_grid_plan
