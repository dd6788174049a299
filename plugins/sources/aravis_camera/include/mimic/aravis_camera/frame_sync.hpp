// The camera-independent half of aravis_camera: pixel-format mapping, buffer checks and the
// grouping of frames from N cameras into synchronised FrameSets (thesis §3.3.4: the sincrovision
// triggers every camera at the same instant, so the frames of one trigger carry timestamps that
// agree to within the cameras' clock offsets). No Aravis here, so that tests and benchmarks can
// drive it with plain data.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mimic/packets/frames.hpp>
#include <optional>
#include <string>
#include <vector>

namespace mimic::aravis {

// GenICam PFNC codes (the values Aravis uses for ArvPixelFormat) and names of the formats mimic
// accepts from a camera. Bayer RGGB 8-bit is the thesis cameras' raw output (§5.1).
struct PixelFormatInfo {
  PixelFormat format;
  uint32_t pfnc;             // e.g. 0x01080009 for BayerRG8
  const char* genicam_name;  // e.g. "BayerRG8"
  const char* param_name;    // the `pixel_format` choice, e.g. "bayer_rggb8"
};
const PixelFormatInfo& pixel_format_info(PixelFormat f);
// The format named by a `pixel_format` choice; throws std::invalid_argument for another word.
PixelFormat pixel_format_from_param(const std::string& name);

// What one camera delivered, as plain data.
struct RawBuffer {
  const uint8_t* data = nullptr;
  size_t size_bytes = 0;
  int width = 0, height = 0;
  int padding_x_bytes = 0;  // bytes at the end of every row (GenICam PaddingX)
  uint32_t pfnc = 0;
};

// Copies a buffer into an Image after checking it is what the camera was configured for: same
// width, height and pixel format, and at least height * (width * bpp + padding) bytes. A mismatch
// throws std::runtime_error naming the camera ("camera 'Basler-1' sent a 640x480 Mono8 buffer of
// 307200 bytes where 1024x768 BayerRG8 was configured").
Image copy_checked(const RawBuffer& buffer, int width, int height, PixelFormat format,
                   const std::string& camera_id);

// Maps one camera's device clock onto the host clock. Camera timestamps are ticks of each
// camera's own counter (GigE Vision: since power-on), so they cannot be compared across cameras
// directly; the host receipt time can, but carries transfer jitter. The offset host - device is
// estimated as the minimum over the last `window` frames (the least-delayed frame), which follows
// a slow drift of the camera's oscillator in either direction.
class ClockMap {
 public:
  explicit ClockMap(size_t window = 50) : window_(window) {}
  // Host time (ns) of a frame's device timestamp; a zero device timestamp (a camera without
  // timestamps) falls back to the host receipt time.
  int64_t to_host_ns(int64_t device_ns, int64_t host_ns);
  // The current estimate of host - device (ns), 0 before the first timestamped frame.
  int64_t offset_ns() const;

 private:
  size_t window_;
  std::deque<int64_t> offsets_ns_;
};

// One camera's frame waiting to be grouped.
struct PendingFrame {
  int64_t t_host_ns = 0;    // trigger instant on the host clock (ClockMap)
  int64_t t_device_ns = 0;  // the camera's own timestamp (0: the camera has none)
  bool ok = true;
  std::string status;  // why not ok (an Aravis buffer status)
  Image image;
};

// A synchronised set: one slot per camera, empty when the camera has no frame for this trigger.
struct Group {
  int64_t t_host_ns = 0;  // mean trigger instant of the members
  std::vector<std::optional<PendingFrame>> slots;
  // Per empty slot: whether the camera had a later frame queued (it missed this trigger) rather
  // than nothing at all.
  std::vector<std::optional<double>> next_frame_after_s;
};

// Groups the frames of N cameras by timestamp. The earliest queued frame defines the trigger;
// every camera whose oldest queued frame lies within `tolerance_s` of it joins the set; a camera
// with nothing queued, or whose oldest frame is later, has lost this trigger's frame. A frame
// that arrives after its set was taken (its time inside that set's window, or earlier) is stale
// and refused by add(): its slot was already reported lost. The tolerance must stay below the
// frame period minus the timing jitter, or the next trigger's frames would look stale.
class FrameGrouper {
 public:
  FrameGrouper(int cameras, double tolerance_s);
  // false: the frame is stale and was not queued.
  bool add(int camera, PendingFrame frame);
  bool has(int camera) const { return !queues_.at(camera).empty(); }
  size_t queued(int camera) const { return queues_.at(camera).size(); }
  void drop_oldest(int camera) {
    if (!queues_.at(camera).empty()) queues_[camera].pop_front();
  }
  bool any() const;
  bool all() const;
  // The next set; requires any().
  Group take();
  int cameras() const { return static_cast<int>(queues_.size()); }

 private:
  std::vector<std::deque<PendingFrame>> queues_;
  int64_t tolerance_ns_;
  std::optional<int64_t> window_end_ns_;  // of the last set taken
};

// Frame index of a set at `t_s` seconds after the first: the trigger count at `fps`, kept
// strictly increasing so that a late set never repeats an index.
int64_t frame_index(double t_s, double fps, int64_t previous);

}  // namespace mimic::aravis
