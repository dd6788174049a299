// A whole demonstration as one path: the pose stream accumulated at end of stream, with the I/O
// events merged by time (thesis §4.4).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "mimic/packet.hpp"
#include "mimic/packets/io_event.hpp"

namespace mimic {

enum class SampleSource : uint8_t {
  tracked,  // measured by the tracker
  filled,   // interpolated across a short gap
  smoothed  // produced by a smoother (resampled or filtered)
};

struct TrajectorySample {
  int64_t frame = -1;
  double t_s = 0.0;
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double speed_mm_s = 0.0;
  SampleSource source = SampleSource::tracked;
  // A tracked sample's LEDs used and reprojection residual (MarkerPose); -1: not a measurement.
  int leds_used = -1;
  double rms_px = -1.0;
};

struct TimeSpan {
  double begin_s = 0.0;
  double end_s = 0.0;
};

struct Trajectory {
  // Continuous pieces; a gap longer than the gap filler's limit splits the path (thesis §4.4.1).
  std::vector<std::vector<TrajectorySample>> pieces;
  std::vector<IoEvent> io;          // sorted by time
  std::vector<TimeSpan> long_gaps;  // reported, not bridged
  // Additive fields:
  double period_s = 0.0;           // nominal sample period (median time step of the tracked poses)
  size_t lost_poses = 0;           // poses the tracker reported lost (dropped by the accumulator)
  size_t filled_samples = 0;       // samples the gap filler interpolated
  size_t glitch_samples = 0;       // samples removed as glitches (no hand can produce them)
  std::vector<std::string> notes;  // one line each, for reports and program headers
  size_t sample_count() const {
    size_t n = 0;
    for (const auto& p : pieces) n += p.size();
    return n;
  }
};
MIMIC_PACKET_TYPE(Trajectory, "trajectory");

}  // namespace mimic
