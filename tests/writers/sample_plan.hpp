// A spray-like motion plan for the writer tests: passes across the demonstrator's workspace with
// the tool pointing down and tilting, varying speeds and blends, the spray output switched on and
// off between passes, and pauses.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include "mimic/packets/motion_plan.hpp"

namespace mimic::testing {

inline PlanStep move_step(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, double v,
                          double blend) {
  PlanStep s;
  s.kind = PlanStep::Kind::move;
  s.move.position_mm = p;
  s.move.orientation = q;
  s.move.speed_mm_s = v;
  s.move.blend_mm = blend;
  return s;
}
inline PlanStep output_step(int n, bool on) {
  PlanStep s;
  s.kind = PlanStep::Kind::set_output;
  s.set_output.output = n;
  s.set_output.on = on;
  s.set_output.signal = "spray";
  return s;
}
inline PlanStep wait_step(double d) {
  PlanStep s;
  s.kind = PlanStep::Kind::wait;
  s.wait.duration_s = d;
  return s;
}

// `passes` passes of `points` moves each; orientations sweep through tool-down tilts and a
// gimbal-lock pose (Ry = 90 deg) so that every Euler convention meets its hard cases.
inline MotionPlan sample_plan(int passes = 6, int points = 40) {
  MotionPlan plan;
  plan.name = "spray demo";
  plan.pl_mm = {0, 12.5, 25, 50, 100, 200, 400, 800, 1600};
  // the approach: the first step of a plan is a move (motion_plan.hpp)
  plan.steps.push_back(move_step({1200, 0, 350}, Eigen::Quaterniond(0, 1, 0, 0), 250, 0));
  int k = 0;
  for (int pass = 0; pass < passes; ++pass) {
    plan.steps.push_back(output_step(1, true));
    for (int i = 0; i < points; ++i, ++k) {
      const double u = double(i) / (points - 1);
      const double x = 750 + 900 * (pass % 2 ? 1 - u : u);
      const double y = -400 + 800 * double(pass) / std::max(1, passes - 1);
      const double z = 150 + 80 * std::sin(3.0 * u + pass);
      // tool down (180 deg about X), tilted about Y and turned about Z along the pass
      Eigen::Quaterniond q = Eigen::AngleAxisd(0.6 * std::sin(0.37 * k), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.4 * std::cos(0.21 * k), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
      if (k % 37 == 5) q = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()) * q.inverse() * q;
      if (k % 2) q.coeffs() = -q.coeffs();  // writers must not care about the sign
      const double v = 40.0 + 360.0 * (0.5 + 0.5 * std::sin(0.13 * k)) + 0.037 * k;
      const double blend = (i == points - 1) ? 0.0 : 2.0 + 28.0 * (0.5 + 0.5 * std::cos(0.7 * k));
      plan.steps.push_back(move_step({x, y, z}, q, v, blend));
    }
    plan.steps.push_back(output_step(1, false));
    if (pass % 2 == 1) plan.steps.push_back(wait_step(0.25 * pass));
  }
  return plan;
}

}  // namespace mimic::testing
