// Gap filling for lost poses (thesis §4.4.1): across a gap up to max_gap_s the position is
// interpolated linearly and the orientation by Slerp (eq. 4.19) at the nominal sample period; a
// longer gap splits the path and is reported with its time span.
#pragma once

#include <string>
#include <vector>

#include "mimic/gap_filler/glitches.hpp"
#include "mimic/packets/trajectory.hpp"

namespace mimic::trajectory {

// The gap filler stage's options: glitch rejection first (glitches.hpp), then gap filling.
struct GapFillOptions : GlitchOptions {
  double max_gap_s = 0.5;
  double period_s = 0;  // 0: the trajectory's period_s (median time step)
};

// A gap is a time step longer than 1.5 periods. Filled samples get source = filled, frame -1
// unless the frame numbers of both ends allow interpolation. Warns once per long gap.
Trajectory fill_gaps(const Trajectory& in, const GapFillOptions& opt,
                     std::vector<std::string>& warnings);

}  // namespace mimic::trajectory
