// Fanuc TP programs as ASCII .ls from a motion plan (thesis §4.4.3). The format: /PROG /ATTR /MN
// /POS /END, numbered /MN lines "%4d:", L P[n] <v>mm/sec FINE|CNTk, DO[n]=ON/OFF, WAIT t(sec),
// positions in XYZWPR.
#pragma once

#include <string>

#include "mimic/packets/motion_plan.hpp"
#include "mimic/packets/robot_program.hpp"

namespace mimic::fanuc {

struct Options {
  std::string name;              // program name; empty: the plan's name
  int name_length = 8;           // program names: upper case, a letter first
  int max_lines = 9999;          // /MN lines per program; longer: part programs CALLed in order
  int user_frame = 1;            // UFRAME_NUM when the plan is in the user frame (else 0 = world)
  int tool = 1;                  // UTOOL_NUM
  double cnt_per_mm = 1.0;       // CNT level per mm of wanted blending (CNT is not a distance)
  double max_speed_mm_s = 2000;  // the largest mm/sec a linear move takes
  std::string config = "N U T, 0, 0, 0";
  std::string date;  // "YY-MM-DD" for /ATTR CREATE/MODIFIED; empty: today (UTC)
};

RobotProgram write(const MotionPlan& plan, const Options& options);

}  // namespace mimic::fanuc
