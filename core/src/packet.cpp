#include "mimic/packet.hpp"

#include <cstdio>

#include "mimic/packets/frames.hpp"

namespace mimic {

std::string Packet::describe() const {
  if (frame_ < 0) return "the end-of-stream " + std::string(type_) + " packet";
  char buf[96];
  std::snprintf(buf, sizeof buf, "frame %lld (t = %.3f s)", static_cast<long long>(frame_), t_s_);
  return buf;
}

const char* to_string(PixelFormat f) {
  switch (f) {
    case PixelFormat::mono8:
      return "mono8";
    case PixelFormat::rgb8:
      return "rgb8";
    case PixelFormat::bgr8:
      return "bgr8";
    case PixelFormat::bayer_rggb8:
      return "bayer_rggb8";
  }
  return "unknown";
}

int channels(PixelFormat f) {
  switch (f) {
    case PixelFormat::mono8:
    case PixelFormat::bayer_rggb8:
      return 1;
    case PixelFormat::rgb8:
    case PixelFormat::bgr8:
      return 3;
  }
  return 0;  // not a format: a corrupt packet
}

}  // namespace mimic
