#include "mimic/live_feed/live_feed.hpp"

#include <charconv>
#include <cmath>

namespace mimic::live_feed {

namespace {
std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "null";
  char buf[48];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return std::string(buf, r.ptr);
}
}  // namespace

std::string pose_line(const MarkerPose& p, const Counts& c) {
  const bool ok = p.status == PoseStatus::ok;
  std::string s = "{\"k\":\"pose\",\"f\":" + std::to_string(p.frame) + ",\"t\":" + num(p.t_s, 4) +
                  ",\"ok\":" + (ok ? "1" : "0");
  if (ok)
    s += ",\"p\":[" + num(p.position_mm.x(), 2) + "," + num(p.position_mm.y(), 2) + "," +
         num(p.position_mm.z(), 2) + "],\"rms\":" + num(p.rms_px, 3);
  s += ",\"leds\":" + std::to_string(p.leds_used) + ",\"why\":" + json_string(p.lost_reason) +
       ",\"n\":" + std::to_string(c.seen) + ",\"lost\":" + std::to_string(c.lost) + "}";
  return s;
}

std::string blobs_line(const BlobSet& b) {
  std::string cams, ok;
  for (size_t i = 0; i < b.cameras.size(); ++i) {
    if (i) cams += ',', ok += ',';
    cams += std::to_string(b.cameras[i].blobs.size());
    ok += b.cameras[i].ok ? '1' : '0';
  }
  return "{\"k\":\"blobs\",\"f\":" + std::to_string(b.frame) + ",\"t\":" + num(b.t_s, 4) +
         ",\"cams\":[" + cams + "],\"ok\":[" + ok + "]}";
}

std::string io_line(const IoEvent& e) {
  return "{\"k\":\"io\",\"t\":" + num(e.t_s, 4) + ",\"s\":" + json_string(e.signal) +
         ",\"v\":" + num(e.value, 3) + "}";
}

std::string end_line(const Counts& c) {
  return "{\"k\":\"end\",\"n\":" + std::to_string(c.seen) + ",\"lost\":" + std::to_string(c.lost) +
         "}";
}

bool RateLimit::pass(double t_s) {
  if (t_s - last_s_ < period_s_ * 0.999) return false;
  last_s_ = t_s;
  return true;
}

}  // namespace mimic::live_feed
