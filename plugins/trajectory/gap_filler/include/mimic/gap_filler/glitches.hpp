// Glitch rejection before smoothing: samples no hand can produce are removed, reported and left
// as gaps for the gap filler, so that a tracking glitch is never smoothed into the path.
//
// A sample is implausible when, against the last accepted samples, its speed, acceleration or
// jerk (first, second and third divided differences in time) is over the human limit plus what
// the tracking noise can add (5 sigma of that difference). A run of implausible samples that ends
// within max_glitch_s at a sample plausible again from before the run is a glitch (a single
// sample off against both neighbours is the shortest run); an implausible step that no later
// sample undoes is a jump: the path is split there. Where more than max_glitch_share of the
// samples of any glitch_window_s are implausible, the demonstration itself is not trusted and
// the span is refused. At 25 Hz the limits make a single sample about 45 mm off against both
// neighbours, and a run entered over 4 m/s (170 mm in one period), implausible; next to a lost
// pose a glitch has one neighbour at the sample period and is judged against the longer step.
//
// Default limits: the minimum-jerk model of human reaching (Flash and Hogan 1985, "The
// coordination of arm movements", J. Neurosci. 5(7), fitted to measured planar arm movements)
// for a fast 0.4 m reach in 0.25 s peaks at 1.875 D/T = 3.0 m/s, 5.77 D/T^2 = 37 m/s^2 and
// 60 D/T^3 = 1540 m/s^3; ISO 13855 takes 2.0 m/s for a hand reaching into a machine. The limits
// are these with a margin: 4 m/s, 50 m/s^2, 2000 m/s^3.
#pragma once

#include <string>
#include <vector>

#include "mimic/packets/trajectory.hpp"

namespace mimic::trajectory {

struct GlitchOptions {
  bool enabled = true;
  double max_speed_mm_s = 4000;
  double max_acceleration_mm_s2 = 50000;
  double max_jerk_mm_s3 = 2.0e6;
  double noise_mm = 1.0;         // tracking noise (per axis sigma) the limits allow for
  double max_glitch_s = 0.2;     // longest run of samples removed as one glitch
  double glitch_window_s = 1.0;  // window of the share test
  double max_glitch_share = 0.3;
};

struct Glitch {
  double begin_s = 0, end_s = 0;  // first and last removed sample (equal for one sample)
  size_t samples = 0;
  double offset_mm = 0;  // largest distance of a removed sample from the line between the
                         // samples accepted on both sides
  std::string limit;     // "speed", "acceleration" or "jerk": what the first sample broke
  double value = 0;      // its speed (mm/s), acceleration (mm/s^2) or jerk (mm/s^3)
};

struct GlitchReport {
  std::vector<Glitch> glitches;
  std::vector<TimeSpan> jumps;  // the path is split at these steps
  size_t removed_samples = 0;
  // One line each: the count, the times and the worst glitch, and every jump.
  std::vector<std::string> messages() const;
};

// Removes glitches from every piece (the removed samples leave time gaps) and splits pieces at
// jumps (recorded in long_gaps). Throws std::runtime_error naming the span where more than
// max_glitch_share of a glitch_window_s is implausible.
Trajectory reject_glitches(const Trajectory& in, const GlitchOptions& opt, GlitchReport& report);

// The plausibility test of sample `next` after the accepted samples `tail` (the last up to three,
// oldest first): empty when plausible, else the limit broken, with its value.
struct Verdict {
  std::string limit;
  double value = 0;
  bool plausible() const { return limit.empty(); }
};
Verdict check_sample(const std::vector<const TrajectorySample*>& tail, const TrajectorySample& next,
                     const GlitchOptions& opt);

}  // namespace mimic::trajectory
