// Synchronised frames from N cameras (thesis §3.3.4: the sincrovision triggers all cameras at
// once).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mimic/packet.hpp"

namespace mimic {

enum class PixelFormat : uint8_t {
  mono8,
  rgb8,        // R, G, B per pixel
  bgr8,        // OpenCV's order
  bayer_rggb8  // raw mosaic: even rows R G R G ..., odd rows G B G B ...
};

const char* to_string(PixelFormat f);
int channels(PixelFormat f);  // bytes per pixel; 0 for a value that is not a format

struct Image {
  int width = 0;
  int height = 0;
  int stride_bytes = 0;  // bytes from one row to the next, >= width * channels(format)
  PixelFormat format = PixelFormat::mono8;
  std::vector<uint8_t> pixels;

  bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }
  const uint8_t* row(int y) const { return pixels.data() + static_cast<size_t>(y) * stride_bytes; }
  uint8_t* row(int y) { return pixels.data() + static_cast<size_t>(y) * stride_bytes; }
};

// One camera's share of a synchronised capture. A lost or corrupt frame keeps its slot (so that
// camera indices stay aligned with the calibration) and says why in `status`.
struct CameraFrame {
  Image image;
  bool ok = true;
  std::string status;  // empty when ok, else e.g. "file cam1/0042.png unreadable"
};

struct FrameSet {
  int64_t frame = 0;  // index since the start of the demonstration
  double t_s = 0.0;   // capture time (trigger instant), seconds since the start
  std::vector<CameraFrame> cameras;
};
// A live source may drop these under load: the next frame's supersede them.
MIMIC_DROPPABLE_PACKET_TYPE(FrameSet, "frames");

}  // namespace mimic
