// The live feed of a running demonstration: one JSON object per line, appended and flushed as the
// run goes, for the operator's panel (mimic serve) to follow. Lines:
//   {"k":"pose","f":FRAME,"t":T,"ok":1,"p":[X,Y,Z],"rms":PX,"leds":N,"why":"","n":SEEN,"lost":LOST}
//   {"k":"blobs","f":FRAME,"t":T,"cams":[N0,N1,...],"ok":[1,0,...]}   blobs seen per camera
//   {"k":"io","t":T,"s":"SIGNAL","v":VALUE}
//   {"k":"end","n":SEEN,"lost":LOST}                                   at the end of the stream
// t in s, positions in mm. n and lost count every pose, also those not written (rate limit).
#pragma once

#include <cstdint>
#include <string>

#include "mimic/json_text.hpp"
#include "mimic/packets/blobs.hpp"
#include "mimic/packets/io_event.hpp"
#include "mimic/packets/pose.hpp"

namespace mimic::live_feed {

struct Counts {
  uint64_t seen = 0, lost = 0;
};

std::string pose_line(const MarkerPose& pose, const Counts& counts);
std::string blobs_line(const BlobSet& blobs);
std::string io_line(const IoEvent& event);
std::string end_line(const Counts& counts);
using mimic::json_string;  // core's (json_text.hpp)

// Lets at most `max_rate_hz` lines a second through, by the data's time (not the wall clock).
class RateLimit {
 public:
  explicit RateLimit(double max_rate_hz) : period_s_(max_rate_hz > 0 ? 1.0 / max_rate_hz : 0.0) {}
  bool pass(double t_s);

 private:
  double period_s_;
  double last_s_ = -1e300;
};

}  // namespace mimic::live_feed
