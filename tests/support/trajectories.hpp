// Trajectories made by hand for the stage tests.
#pragma once

#include "mimic/packets/trajectory.hpp"

namespace mimic_test {

// n samples at 25 Hz along x from (800, y_mm, 200) mm at speed_mm_s: one straight piece.
inline mimic::Trajectory straight_line(int n, double speed_mm_s, double y_mm = 0.0) {
  mimic::Trajectory t;
  t.pieces.emplace_back();
  for (int i = 0; i < n; ++i) {
    mimic::TrajectorySample s;
    s.frame = i;
    s.t_s = i * 0.04;
    s.position_mm = {800.0 + speed_mm_s * s.t_s, y_mm, 200.0};
    t.pieces[0].push_back(s);
  }
  t.period_s = 0.04;
  return t;
}

}  // namespace mimic_test
