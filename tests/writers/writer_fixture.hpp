// What the writer tests share: the five writers, each paired with its independent reader
// (readers.hpp), and a spray demonstration with its trigger events against which a program's
// outputs are measured where, by each controller's rule, they switch on the path (the ground
// truth: the demonstrated samples interpolated at the event time, never the plan or the program).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "mimic/abb_rapid/abb_rapid.hpp"
#include "mimic/fanuc_ls/fanuc_ls.hpp"
#include "mimic/kuka_krl/kuka_krl.hpp"
#include "mimic/motoman_inform/motoman_inform.hpp"
#include "mimic/packets/trajectory.hpp"
#include "mimic/urscript/urscript.hpp"
#include "writers/readers.hpp"

namespace mimic::testing {

// A writer with default options, its reader, and where a plain output after a move fires.
struct Writer {
  std::string name;
  std::function<RobotProgram(const MotionPlan&)> write;
  std::function<ReadProgram(const RobotProgram&)> read;
  std::function<double(const ReadStep&)> zone_mm;
};

// Whether the readers hold programs to each controller's size limits (lines per module or
// program, JBI lines) or read programs of any length.
enum class ReadLimits { controller, none };

// The five writers. pl_mm: the robot cell's Motoman PL distances (RobotCell::pl_mm), needed only
// by Motoman's zone_mm.
inline std::vector<Writer> every_writer(ReadLimits limits = ReadLimits::controller,
                                        std::vector<double> pl_mm = {}) {
  const bool none = limits == ReadLimits::none;
  // A fine point (blend < 0 or level < 0 as read) has no zone.
  const auto blend = [](const ReadStep& m) { return std::max(0.0, m.blend_mm); };
  return {
      {"motoman_inform", [](const MotionPlan& p) { return motoman::write(p, {}); },
       [none](const RobotProgram& p) {
         return none ? read_motoman(p, {8, 100000}) : read_motoman(p);
       },
       [pl_mm](const ReadStep& m) { return m.level < 0 ? 0.0 : pl_mm.at(size_t(m.level)); }},
      {"abb_rapid", [](const MotionPlan& p) { return abb::write(p, {}); },
       [none](const RobotProgram& p) { return none ? read_abb(p, 100000) : read_abb(p); }, blend},
      {"kuka_krl", [](const MotionPlan& p) { return kuka::write(p, {}); },
       [none](const RobotProgram& p) { return none ? read_kuka(p, 100000) : read_kuka(p); }, blend},
      // CNT is no distance; the writer's model is cnt_per_mm = 1 (CNTk rounds about k mm)
      {"fanuc_ls", [](const MotionPlan& p) { return fanuc::write(p, {}); },
       [](const RobotProgram& p) { return read_fanuc(p); },
       [](const ReadStep& m) { return double(std::max(0, m.level)); }},
      {"urscript", [](const MotionPlan& p) { return ur::write(p, {}); },
       [](const RobotProgram& p) { return read_urscript(p); }, blend},
  };
}

// A spray demonstration unlike the writers' sample plan: four passes along y with a wave in x and
// z, sampled at 25 Hz, eased from rest to about 500 mm/s and back, the spray switched on while the
// tool speeds up (about 400 mm/s) and off while it slows down, at times between samples.
struct SprayDemo {
  mimic::Trajectory trajectory;
  std::vector<double> arc_mm;  // arc length at each sample
};

inline SprayDemo spray_demonstration() {
  SprayDemo d;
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

// The demonstrated position, arc length and speed at time t (linear between samples).
struct Truth {
  Eigen::Vector3d position_mm;
  double arc_mm, speed_mm_s;
};
inline Truth demonstrated_at(const SprayDemo& d, double t) {
  const auto& p = d.trajectory.pieces[0];
  size_t i = 1;
  while (i + 1 < p.size() && p[i].t_s < t) ++i;
  const double dt = p[i].t_s - p[i - 1].t_s, u = (t - p[i - 1].t_s) / dt;
  return {p[i - 1].position_mm + u * (p[i].position_mm - p[i - 1].position_mm),
          d.arc_mm[i - 1] + u * (d.arc_mm[i] - d.arc_mm[i - 1]),
          (d.arc_mm[i] - d.arc_mm[i - 1]) / dt};
}

// The arc length of the demonstrated path at its point closest to x, searched within 100 mm of
// arc s0 (a path may cross itself), and the distance to that point.
inline std::pair<double, double> arc_of(const SprayDemo& d, const Eigen::Vector3d& x, double s0) {
  const auto& p = d.trajectory.pieces[0];
  double best = 1e300, arc = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    if (std::abs(d.arc_mm[i] - s0) > 100 && std::abs(d.arc_mm[i - 1] - s0) > 100) continue;
    const Eigen::Vector3d a = p[i - 1].position_mm, ab = p[i].position_mm - a;
    const double u =
        ab.squaredNorm() > 0 ? std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    const double dist = (a + u * ab - x).norm();
    if (dist < best) best = dist, arc = d.arc_mm[i - 1] + u * (d.arc_mm[i] - d.arc_mm[i - 1]);
  }
  return {arc, best};
}

// The control of a trigger measure: where output step `i` would fire as a plain output line
// right after the program's target nearest to the demonstrated switch point: with a blended
// target, at the start of its blend, too early.
inline Eigen::Vector3d plain_output_position(ReadProgram read, size_t i,
                                             const Eigen::Vector3d& switch_mm,
                                             const std::function<double(const ReadStep&)>& zone) {
  auto& o = read.steps[i];
  o.trigger = ReadStep::Trigger::plain;
  double nearest = 1e300;
  for (size_t j = 0; j < read.steps.size(); ++j)
    if (read.steps[j].kind == ReadStep::Kind::move &&
        (read.steps[j].position_mm - switch_mm).norm() < nearest)
      nearest = (read.steps[j].position_mm - switch_mm).norm(), o.move = long(j);
  return trigger_position(read, i, zone);
}

// The worst trigger errors of a program against the demonstration (measure).
struct Errors {
  double worst_path_mm = 0, worst_offset_mm = 0, worst_plain_mm = 0;
  size_t outputs = 0;
};

// Every output of the program against the demonstrated switch points, in order.
inline Errors measure(const SprayDemo& demo, const Writer& lang, const RobotProgram& prog) {
  ReadProgram read = lang.read(prog);
  Errors e;
  size_t k = 0;
  for (size_t i = 0; i < read.steps.size(); ++i) {
    if (read.steps[i].kind != ReadStep::Kind::output) continue;
    EXPECT_LT(k, demo.trajectory.io.size()) << lang.name << ": more outputs than events";
    if (k >= demo.trajectory.io.size()) break;
    const auto& ev = demo.trajectory.io[k++];
    EXPECT_EQ(read.steps[i].on, ev.value > 0.5) << lang.name << " output " << k;
    const Truth truth = demonstrated_at(demo, ev.t_s);
    const Eigen::Vector3d at = trigger_position(read, i, lang.zone_mm);
    const auto [arc, offset] = arc_of(demo, at, truth.arc_mm);
    e.worst_path_mm = std::max(e.worst_path_mm, std::abs(arc - truth.arc_mm));
    e.worst_offset_mm = std::max(e.worst_offset_mm, (at - truth.position_mm).norm());
    const Eigen::Vector3d early = plain_output_position(read, i, truth.position_mm, lang.zone_mm);
    e.worst_plain_mm = std::max(e.worst_plain_mm, (early - truth.position_mm).norm());
    ++e.outputs;
  }
  EXPECT_EQ(k, demo.trajectory.io.size()) << lang.name << ": outputs missing";
  return e;
}

}  // namespace mimic::testing
