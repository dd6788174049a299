// Outputs switch where the operator switched: a demonstrated spray path with its trigger events
// goes through the segmenter and every writer; each independent reader (readers.hpp) says where,
// by its controller's rule, the output switches on the path, and that point is compared with the
// demonstrated path at the time of the event (the ground truth: the samples themselves,
// interpolated at the event time, never the plan or the program).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

#include "mimic/abb_rapid/abb_rapid.hpp"
#include "mimic/fanuc_ls/fanuc_ls.hpp"
#include "mimic/kuka_krl/kuka_krl.hpp"
#include "mimic/motoman_inform/motoman_inform.hpp"
#include "mimic/packets/trajectory.hpp"
#include "mimic/robot_cell.hpp"
#include "mimic/segmenter/segment.hpp"
#include "mimic/urscript/urscript.hpp"
#include "writers/readers.hpp"

namespace {

using mimic::MotionPlan;
using mimic::PlanStep;
using mimic::RobotProgram;
using mimic::testing::ReadProgram;
using mimic::testing::ReadStep;

// A spray demonstration unlike the writers' sample plan: four passes along y with a wave in x and
// z, sampled at 25 Hz, eased from rest to about 500 mm/s and back, the spray switched on while the
// tool speeds up (about 400 mm/s) and off while it slows down, at times between samples.
struct Demo {
  mimic::Trajectory trajectory;
  std::vector<double> arc_mm;  // arc length at each sample
};

Demo demonstration() {
  Demo d;
  std::vector<mimic::TrajectorySample> piece;
  const double dt = 0.04;
  double t = 0, s = 0;
  auto add = [&](const mimic::TrajectorySample& p) {
    if (!piece.empty()) s += (p.position_mm - piece.back().position_mm).norm();
    d.arc_mm.push_back(s);
    piece.push_back(p);
  };
  for (int pass = 0; pass < 4; ++pass) {
    const double x0 = 850 + 180 * pass;
    if (pass > 0) {  // across to the next pass in 0.4 s, a quarter circle
      const mimic::TrajectorySample last = piece.back();
      const Eigen::Vector3d next(x0 + 25 * std::sin(pass), last.position_mm.y(), 180);
      for (int i = 1; i < 10; ++i, t += dt) {
        mimic::TrajectorySample p = last;
        const double a = 0.5 * M_PI * i / 10.0;
        p.t_s = t;
        p.position_mm = last.position_mm + (next - last.position_mm) * (1 - std::cos(a));
        p.position_mm.y() += (pass % 2 ? 30 : -30) * std::sin(2 * a);
        add(p);
      }
    }
    for (int i = 0; i < 60; ++i, t += dt) {
      const double u = i / 59.0;
      // eased along the pass: slow at both ends, about 400 mm/s in the middle
      const double e = 0.5 - 0.5 * std::cos(M_PI * u);
      const double y = (pass % 2 ? 380 - 760 * e : -380 + 760 * e);
      mimic::TrajectorySample p;
      p.frame = long(piece.size());
      p.t_s = t;
      p.position_mm = {x0 + 25 * std::sin(5 * u + pass), y, 180 + 40 * std::sin(3 * u)};
      p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                                         Eigen::AngleAxisd(0.2 * u, Eigen::Vector3d::UnitY()));
      add(p);
    }
    const double pass_begin = t - 60 * dt;
    d.trajectory.io.push_back({pass_begin + 0.717 + 0.05 * pass, "spray", 1.0});
    d.trajectory.io.push_back({t - 0.691 - 0.03 * pass, "spray", 0.0});
  }
  d.trajectory.pieces.push_back(piece);
  d.trajectory.period_s = dt;
  return d;
}

// The demonstrated position and arc length at time t (linear between samples).
std::pair<Eigen::Vector3d, double> demonstrated_at(const Demo& d, double t) {
  const auto& p = d.trajectory.pieces[0];
  size_t i = 1;
  while (i + 1 < p.size() && p[i].t_s < t) ++i;
  const double u = (t - p[i - 1].t_s) / (p[i].t_s - p[i - 1].t_s);
  return {p[i - 1].position_mm + u * (p[i].position_mm - p[i - 1].position_mm),
          d.arc_mm[i - 1] + u * (d.arc_mm[i] - d.arc_mm[i - 1])};
}

// The arc length of the demonstrated path at its point closest to x, searched near arc s0.
std::pair<double, double> arc_of(const Demo& d, const Eigen::Vector3d& x, double s0) {
  const auto& p = d.trajectory.pieces[0];
  double best = 1e300, arc = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    if (std::abs(d.arc_mm[i] - s0) > 200) continue;
    const Eigen::Vector3d a = p[i - 1].position_mm, ab = p[i].position_mm - a;
    const double u = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double dist = (a + u * ab - x).norm();
    if (dist < best) best = dist, arc = d.arc_mm[i - 1] + u * (d.arc_mm[i] - d.arc_mm[i - 1]);
  }
  return {arc, best};
}

// The segmenter's plan, made to flow through its switch points: it ends a segment at each I/O
// change with a fine point; with positioned outputs the robot need not stop there, and a blended
// switch point is the case where a plain output line fires early.
MotionPlan flowing(MotionPlan plan, double blend_mm) {
  for (size_t i = 0; i + 2 < plan.steps.size(); ++i)
    if (plan.steps[i].kind == PlanStep::Kind::move &&
        plan.steps[i + 1].kind == PlanStep::Kind::set_output &&
        plan.steps[i + 2].kind == PlanStep::Kind::move && plan.steps[i].move.blend_mm == 0)
      plan.steps[i].move.blend_mm = blend_mm;
  return plan;
}

struct Language {
  const char* name;
  std::function<RobotProgram(const MotionPlan&)> write;
  std::function<ReadProgram(const RobotProgram&)> read;
  std::function<double(const ReadStep&)> zone_mm;  // where a plain output after a move fires
};

std::vector<Language> languages(const std::vector<double>& pl_mm) {
  return {
      {"motoman_inform", [](const MotionPlan& p) { return mimic::motoman::write(p, {}); },
       [](const RobotProgram& p) {
         return mimic::testing::read_motoman(p, {8, 100000});
       },
       [pl_mm](const ReadStep& m) { return pl_mm.at(size_t(m.level)); }},
      {"abb_rapid", [](const MotionPlan& p) { return mimic::abb::write(p, {}); },
       [](const RobotProgram& p) { return mimic::testing::read_abb(p, 100000); },
       [](const ReadStep& m) { return m.blend_mm; }},
      {"kuka_krl", [](const MotionPlan& p) { return mimic::kuka::write(p, {}); },
       [](const RobotProgram& p) { return mimic::testing::read_kuka(p, 100000); },
       [](const ReadStep& m) { return m.blend_mm; }},
      // CNT is no distance; the writer's model is cnt_per_mm = 1 (CNTk rounds about k mm)
      {"fanuc_ls", [](const MotionPlan& p) { return mimic::fanuc::write(p, {}); },
       [](const RobotProgram& p) { return mimic::testing::read_fanuc(p); },
       [](const ReadStep& m) { return double(m.level); }},
      {"urscript", [](const MotionPlan& p) { return mimic::ur::write(p, {}); },
       [](const RobotProgram& p) { return mimic::testing::read_urscript(p); },
       [](const ReadStep& m) { return m.blend_mm; }},
  };
}

struct Errors {
  double worst_path_mm = 0, worst_offset_mm = 0, worst_plain_mm = 0;
  size_t outputs = 0;
};

// Every output of the program against the demonstrated switch points, in order.
Errors measure(const Demo& demo, const Language& lang, const RobotProgram& prog) {
  ReadProgram read = lang.read(prog);
  Errors e;
  size_t k = 0;
  for (size_t i = 0; i < read.steps.size(); ++i) {
    if (read.steps[i].kind != ReadStep::Kind::output) continue;
    EXPECT_LT(k, demo.trajectory.io.size()) << lang.name << ": more outputs than events";
    if (k >= demo.trajectory.io.size()) break;
    const auto& ev = demo.trajectory.io[k++];
    EXPECT_EQ(read.steps[i].on, ev.value > 0.5) << lang.name << " output " << k;
    const auto [truth, truth_arc] = demonstrated_at(demo, ev.t_s);
    const Eigen::Vector3d at = mimic::testing::trigger_position(read, i, lang.zone_mm);
    const auto [arc, offset] = arc_of(demo, at, truth_arc);
    e.worst_path_mm = std::max(e.worst_path_mm, std::abs(arc - truth_arc));
    e.worst_offset_mm = std::max(e.worst_offset_mm, (at - truth).norm());
    // The control: the same output as a plain line right after the target at the switch point.
    ReadProgram plain = read;
    auto& o = plain.steps[i];
    o.trigger = ReadStep::Trigger::plain;
    double nearest = 1e300;
    for (size_t j = 0; j < plain.steps.size(); ++j)
      if (plain.steps[j].kind == ReadStep::Kind::move &&
          (plain.steps[j].position_mm - truth).norm() < nearest)
        nearest = (plain.steps[j].position_mm - truth).norm(), o.move = long(j);
    const Eigen::Vector3d early = mimic::testing::trigger_position(plain, i, lang.zone_mm);
    e.worst_plain_mm = std::max(e.worst_plain_mm, (early - truth).norm());
    ++e.outputs;
  }
  EXPECT_EQ(k, demo.trajectory.io.size()) << lang.name << ": outputs missing";
  return e;
}

TEST(IoTriggers, OutputsSwitchWhereTheOperatorSwitched) {
  const Demo demo = demonstration();
  const mimic::RobotCell robot = mimic::demonstrator_robot_cell();
  mimic::trajectory::SegmentOptions opt;  // the defaults, as a pipeline gets them
  mimic::trajectory::SegmentReport rep;
  const MotionPlan segmented =
      mimic::trajectory::segment_trajectory(demo.trajectory, robot, opt, rep);
  const MotionPlan flows = flowing(segmented, 10.0);
  std::cout << "  trigger error per writer (path distance / distance to the demonstrated switch "
               "point, mm), plan from the segmenter with its default blend "
            << opt.tolerance_mm << " mm, and flowing through the switch points (10 mm):\n";
  for (const auto& lang : languages(robot.pl_mm)) {
    for (const MotionPlan* plan : {&segmented, &flows}) {
      const Errors e = measure(demo, lang, lang.write(*plan));
      std::printf(
          "    %-15s %-9s %zu outputs: worst %.3f mm along the path, %.3f mm away; a "
          "plain output line: %.3f mm\n",
          lang.name, plan == &flows ? "flowing" : "segmenter", e.outputs, e.worst_path_mm,
          e.worst_offset_mm, e.worst_plain_mm);
      EXPECT_EQ(e.outputs, demo.trajectory.io.size()) << lang.name;
      EXPECT_LE(e.worst_path_mm, 2.0) << lang.name;
      EXPECT_LE(e.worst_offset_mm, 2.0) << lang.name;
      // The measure can fail: on the flowing plan a plain output line would fire early.
      if (plan == &flows) {
        EXPECT_GT(e.worst_plain_mm, 2.0) << lang.name;
      }
    }
  }
}

// A trigger shared by two outputs at one point, and an output at the very first target.
TEST(IoTriggers, TwoOutputsAtOnePoint) {
  Demo demo = demonstration();
  auto& io = demo.trajectory.io;
  io.insert(io.begin() + 1, {io[0].t_s, "turntable", 1.0});
  io.push_back({io.back().t_s, "turntable", 0.0});
  const mimic::RobotCell robot = mimic::demonstrator_robot_cell();
  mimic::trajectory::SegmentReport rep;
  const MotionPlan plan =
      flowing(mimic::trajectory::segment_trajectory(demo.trajectory, robot, {}, rep), 10.0);
  for (const auto& lang : languages(robot.pl_mm)) {
    if (std::string(lang.name) == "fanuc_ls") continue;  // one DB option per motion line
    const Errors e = measure(demo, lang, lang.write(plan));
    EXPECT_EQ(e.outputs, io.size()) << lang.name;
    EXPECT_LE(e.worst_offset_mm, 2.0) << lang.name;
  }
}

}  // namespace
