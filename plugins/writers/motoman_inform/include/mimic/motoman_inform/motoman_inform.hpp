// MOTOMAN INFORM job files (.JBI) from a motion plan (thesis §4.4.3). The format and its limits:
// CRLF, NOP...END, ///NPOS, ///RCONF with 24 fields, C%05d records, MOVL V= in mm/s with 0.1
// resolution, PL 0-8, DOUT OT#(n), TIMER T=.
#pragma once

#include <string>
#include <vector>

#include "mimic/packets/motion_plan.hpp"
#include "mimic/packets/robot_program.hpp"

namespace mimic::motoman {

struct Options {
  std::string name;      // job name; empty: the plan's name
  int name_length = 8;   // NX100: 8; DX100/DX200/YRC1000: up to 32
  int max_lines = 2000;  // lines per job file; longer programs are split (RoboDK pages at 2000)
  int tool = 0;          // ///TOOL
  int user_frame = 1;    // ///USER when the plan is in the user frame (1-63)
  // ///RCONF flags, comma-separated 0/1 (flip, lower arm, rear, R>=180, T>=180, S>=180, ...),
  // padded with 0 to 24 fields
  std::string rconf = "1,0,0,0,0,0";
  std::vector<double> pl_mm;  // blending distance of PL=0..8; empty: the plan's, else the default
  std::string date;           // "YYYY/MM/DD HH:MM"; empty: now (UTC)
  std::string comment = "mimic";  // ///COMM, cut to 32 characters
};

// PL1-PL8 sizes are controller parameters (S1CxG033-040) whose defaults we could not verify; this
// table is only used when neither the robot resource nor the plan gives one: the geometric series
// 12.5, 25, ... mm often quoted for DX100 (unverified).
const std::vector<double>& default_pl_mm();

// The ///RCONF flags of `rconf`; throws std::runtime_error naming the bad field or count.
std::vector<int> parse_rconf(const std::string& rconf);

// Largest level k with pl_mm[k] <= blend_mm (never blends more than asked); 0 for blend 0.
int pl_level(const std::vector<double>& pl_mm, double blend_mm);

// One job when it fits in max_lines, else numbered jobs NAME_01, NAME_02, ... plus the main job
// NAME that CALLs them in order. Throws std::runtime_error on a plan that cannot be written.
RobotProgram write(const MotionPlan& plan, const Options& options);

}  // namespace mimic::motoman
