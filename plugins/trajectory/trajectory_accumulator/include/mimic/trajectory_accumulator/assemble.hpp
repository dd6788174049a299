// Trajectory assembly (thesis §4.4 and Fig. 4.16): the pose stream becomes one
// trajectory at end of stream, the I/O event list is merged by time.
#pragma once

#include <string>
#include <vector>

#include "mimic/packets/io_event.hpp"
#include "mimic/packets/pose.hpp"
#include "mimic/packets/trajectory.hpp"

namespace mimic::trajectory {

// Handling, documented and tested:
//  - no pose, or no pose with status ok: throws (names the count and the first lost reason);
//  - a pose with status ok but a NaN/inf coordinate or quaternion: treated as lost, warned;
//  - a timestamp earlier than the previous pose's: throws naming both frames and times;
//  - a duplicate timestamp (equal to the previous one): the later pose is dropped, warned;
//  - I/O events: sorted by time (stable); an event outside [first, last pose time] is moved to
//    that end and warned (its action then happens before the first or after the last move);
//    a NaN time throws.
// The result is one piece of tracked samples; lost poses leave time gaps for the gap filler.
Trajectory assemble_trajectory(const std::vector<MarkerPose>& poses, std::vector<IoEvent> io,
                               std::vector<std::string>& warnings);

// Median time step of consecutive samples (0 for fewer than 2).
double median_period_s(const std::vector<TrajectorySample>& samples);

}  // namespace mimic::trajectory
