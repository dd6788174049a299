// ABB RAPID modules (.mod) from a motion plan (thesis §4.4.3). The format: robtargets
// [[x,y,z],[q1..q4],conf,extax] with q1 = w, MoveL ToPoint, speeddata, zonedata, tool \WObj;
// SetDO; WaitTime.
#pragma once

#include <string>

#include "mimic/packets/motion_plan.hpp"
#include "mimic/packets/robot_program.hpp"

namespace mimic::abb {

struct Options {
  std::string name;                   // module name; empty: the plan's name
  int max_lines = 5000;               // lines per module; longer programs get part modules
  std::string tool = "tool0";         // tooldata
  std::string wobj = "wobj0";         // wobjdata (the user frame when the plan is in it)
  std::string signal_prefix = "DO_";  // output n is the signal <prefix>n
  double v_ori_deg_s = 500;           // speeddata elements besides v_tcp (RAPID's defaults)
  double v_leax_mm_s = 5000;
  double v_reax_deg_s = 1000;
};

// RAPID identifiers: a letter first, letters, digits and '_', at most 32 characters.
constexpr size_t kMaxIdentifier = 32;

// NAME.mod with PROC main(); when longer than max_lines, NAME.mod holds main(), the speed and
// zone data, and calls NAME_1 ... NAME_k, each in its own module NAME_k.mod with its robtargets.
// Zones larger than half the distance to a neighbouring target are reduced to it (the
// controller would do so silently) and counted in the program's notes.
RobotProgram write(const MotionPlan& plan, const Options& options);

}  // namespace mimic::abb
