// Outputs switch where the operator switched, in plans the segmenter makes itself: a spray
// demonstration with known switch instants goes through segment_trajectory with its defaults and
// every writer; each independent reader (readers.hpp) says where, by its controller's rule, the
// output switches on the path, and that point is compared with the demonstration at the switch
// instant (the samples interpolated at the event time: the ground truth, never the plan).
//
// The plan must flow through a switch made in motion (a blended target, a positioned output)
// and keep a fine point where the process needs one: the end of the path and a stop (the
// operator's dwell, still for at least min_stop_s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "mimic/packets/trajectory.hpp"
#include "mimic/robot_cell.hpp"
#include "mimic/segmenter/segment.hpp"
#include "writers/readers.hpp"
#include "writers/writer_fixture.hpp"

namespace {

using mimic::MotionPlan;
using mimic::PlanStep;
using mimic::RobotProgram;
using mimic::testing::arc_of;
using mimic::testing::demonstrated_at;
using mimic::testing::every_writer;
using mimic::testing::plain_output_position;
using mimic::testing::ReadLimits;
using mimic::testing::ReadProgram;
using mimic::testing::ReadStep;
using mimic::testing::Truth;

constexpr double kPi = std::numbers::pi;

// An elliptical spray sweep in a tilted plane, sampled at 30 Hz: one loop eased from rest in 4 s
// (up to about 780 mm/s), a dwell of 1.2 s, then one and a quarter loops in 4 s the other way
// round. The spray switches at instants between samples: on while speeding up, off and on at
// speed, off during the dwell (a stop), on again and off while slowing down.
struct Demo : mimic::testing::SprayDemo {
  double dwell_begin_s = 0, dwell_end_s = 0;
};

Eigen::Vector3d on_ellipse(double theta) {
  const Eigen::Vector3d centre(1150, 0, 220);
  const Eigen::Vector3d e1 = Eigen::Vector3d(1, 0, 0.3).normalized();
  const Eigen::Vector3d e2 = Eigen::Vector3d(0, 1, -0.15).normalized();
  const Eigen::Vector3d n = e1.cross(e2).normalized();
  return centre + 200 * std::cos(theta) * e1 + 300 * std::sin(theta) * e2 +
         12 * std::sin(3 * theta) * n;
}

Demo demonstration() {
  Demo d;
  std::vector<mimic::TrajectorySample> piece;
  const double dt = 1.0 / 30;
  auto add = [&](double t, double theta, const Eigen::Vector3d& jitter) {
    mimic::TrajectorySample s;
    s.frame = long(piece.size());
    s.t_s = t;
    s.position_mm = on_ellipse(theta) + jitter;
    s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()) *
                                       Eigen::AngleAxisd(0.15 * theta, Eigen::Vector3d::UnitZ()));
    if (!piece.empty())
      d.arc_mm.push_back(d.arc_mm.back() + (s.position_mm - piece.back().position_mm).norm());
    else
      d.arc_mm.push_back(0);
    piece.push_back(s);
  };
  const double loop_s = 4.0, dwell_s = 1.2;
  int i = 0;  // sample index
  // the first loop: theta 0 -> 2 pi, eased (1 - cos)
  for (; i * dt <= loop_s + 1e-9; ++i) {
    const double u = i * dt / loop_s;
    add(i * dt, 2 * kPi * (0.5 - 0.5 * std::cos(kPi * u)), Eigen::Vector3d::Zero());
  }
  d.dwell_begin_s = loop_s;
  // the dwell: still but for a tracker's jitter of a few hundredths of a millimetre
  for (; i * dt <= loop_s + dwell_s + 1e-9; ++i)
    add(i * dt, 2 * kPi, 0.03 * Eigen::Vector3d(std::sin(7.0 * i), std::cos(5.0 * i), 0));
  d.dwell_end_s = loop_s + dwell_s;
  // the second part: theta 2 pi -> -0.5 pi (backwards), eased
  const double t0 = piece.back().t_s;
  for (int j = 1; j * dt <= loop_s + 1e-9; ++j) {
    const double u = j * dt / loop_s;
    add(t0 + j * dt, 2 * kPi - 2.5 * kPi * (0.5 - 0.5 * std::cos(kPi * u)),
        Eigen::Vector3d::Zero());
  }
  d.trajectory.pieces.push_back(piece);
  d.trajectory.period_s = dt;
  d.trajectory.io = {{0.817, "spray", 1.0}, {2.071, "spray", 0.0}, {2.893, "spray", 1.0},
                     {4.611, "spray", 0.0}, {6.286, "spray", 1.0}, {8.627, "spray", 0.0}};
  return d;
}

MotionPlan segmented(const Demo& demo, bool blend_at_io = true) {
  mimic::trajectory::SegmentOptions opt;  // the defaults, as a pipeline gets them
  opt.blend_at_io = blend_at_io;
  mimic::trajectory::SegmentReport rep;
  return mimic::trajectory::segment_trajectory(demo.trajectory, mimic::demonstrator_robot_cell(),
                                               opt, rep);
}

bool in_dwell(const Demo& d, double t) { return t > d.dwell_begin_s && t < d.dwell_end_s; }

// The blend of the move right before each output step of the plan, in output order.
std::vector<double> switch_blends(const MotionPlan& plan) {
  std::vector<double> out;
  double blend = -1;
  for (const auto& s : plan.steps) {
    if (s.kind == PlanStep::Kind::move) blend = s.move.blend_mm;
    if (s.kind == PlanStep::Kind::wait) blend = 0;  // the robot is still
    if (s.kind == PlanStep::Kind::set_output) out.push_back(blend);
  }
  return out;
}

TEST(SegmenterTriggers, PlansFlowThroughSwitchesInMotionAndStopAtDwellsAndTheEnd) {
  const Demo demo = demonstration();
  const MotionPlan plan = segmented(demo);
  const auto& io = demo.trajectory.io;
  const std::vector<double> blends = switch_blends(plan);
  ASSERT_EQ(blends.size(), io.size());
  for (size_t k = 0; k < io.size(); ++k) {
    if (in_dwell(demo, io[k].t_s))
      EXPECT_EQ(blends[k], 0.0) << "switch " << k << " in the dwell: the robot stands still";
    else
      EXPECT_GT(blends[k], 0.0) << "switch " << k << " at t = " << io[k].t_s << " s in motion";
  }
  // the dwell is a stop: a wait step, and the move into it is a fine point
  bool wait_seen = false;
  for (size_t i = 1; i < plan.steps.size(); ++i)
    if (plan.steps[i].kind == PlanStep::Kind::wait) {
      wait_seen = true;
      for (size_t j = i; j-- > 0;)
        if (plan.steps[j].kind == PlanStep::Kind::move) {
          EXPECT_EQ(plan.steps[j].move.blend_mm, 0.0) << "the move into the dwell";
          break;
        }
    }
  EXPECT_TRUE(wait_seen) << "the dwell must be a stop";
  // the end of the path is a fine point
  for (size_t j = plan.steps.size(); j-- > 0;)
    if (plan.steps[j].kind == PlanStep::Kind::move) {
      EXPECT_EQ(plan.steps[j].move.blend_mm, 0.0) << "the last move";
      break;
    }
  // blend_at_io: false restores a fine point at every switch
  for (double b : switch_blends(segmented(demo, false))) EXPECT_EQ(b, 0.0);
}

TEST(SegmenterTriggers, EveryControllerSwitchesWithinTwoMillimetresOfTheOperator) {
  const Demo demo = demonstration();
  const mimic::RobotCell robot = mimic::demonstrator_robot_cell();
  const MotionPlan plan = segmented(demo);
  const auto& io = demo.trajectory.io;
  std::printf(
      "  switch error per writer: path distance from where the controller fires to the "
      "demonstrated switch point (mm), plan from the segmenter's defaults\n");
  for (const auto& lang : every_writer(ReadLimits::none, robot.pl_mm)) {
    const ReadProgram read = lang.read(lang.write(plan));
    size_t k = 0;
    double worst_path_mm = 0, worst_offset_mm = 0, worst_plain_mm = 0, speed_at_worst = 0;
    double dwell_mm = 0;
    for (size_t i = 0; i < read.steps.size(); ++i) {
      if (read.steps[i].kind != ReadStep::Kind::output) continue;
      ASSERT_LT(k, io.size()) << lang.name << ": more outputs than switches";
      const auto& ev = io[k++];
      EXPECT_EQ(read.steps[i].on, ev.value > 0.5) << lang.name << " output " << k;
      EXPECT_EQ(read.steps[i].output, 1) << lang.name << " output " << k;
      const Truth truth = demonstrated_at(demo, ev.t_s);
      const Eigen::Vector3d at = mimic::testing::trigger_position(read, i, lang.zone_mm);
      const auto [arc, offset] = arc_of(demo, at, truth.arc_mm);
      const double path_mm = std::abs(arc - truth.arc_mm);
      EXPECT_LE(path_mm, 2.0) << lang.name << " output " << k << " at t = " << ev.t_s << " s";
      EXPECT_LE((at - truth.position_mm).norm(), 2.0) << lang.name << " output " << k;
      if (in_dwell(demo, ev.t_s)) {  // along the path means little where the tool is still
        dwell_mm = std::max(dwell_mm, (at - truth.position_mm).norm());
        continue;
      }
      if (path_mm >= worst_path_mm) worst_path_mm = path_mm, speed_at_worst = truth.speed_mm_s;
      worst_offset_mm = std::max(worst_offset_mm, (at - truth.position_mm).norm());
      // The control, for switches in motion: the robot passes the switch point blended, where a
      // plain output line after its target would fire at the start of its blend, too early.
      {
        const Eigen::Vector3d early =
            plain_output_position(read, i, truth.position_mm, lang.zone_mm);
        worst_plain_mm = std::max(worst_plain_mm, (early - truth.position_mm).norm());
        EXPECT_GT(lang.zone_mm(read.steps[size_t(read.steps[i].move)]), 0.0)
            << lang.name << " output " << k << ": the robot must not stop at a switch in motion";
      }
    }
    EXPECT_EQ(k, io.size()) << lang.name << ": outputs missing";
    std::printf(
        "    %-15s %zu outputs: in motion worst %.3f mm along the path (at %.0f mm/s), %.3f mm "
        "away (a plain output line there: %.3f mm); in the dwell %.3f mm away\n",
        lang.name.c_str(), k, worst_path_mm, speed_at_worst, worst_offset_mm, worst_plain_mm,
        dwell_mm);
    EXPECT_GT(worst_plain_mm, 2.0) << lang.name << ": the measure must be able to fail";
  }
}

}  // namespace
