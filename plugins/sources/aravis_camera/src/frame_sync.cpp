#include "mimic/aravis_camera/frame_sync.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace mimic::aravis {

namespace {

// PFNC: 0x01 mono / 0x02 colour, bits per pixel, id (GenICam Pixel Format Naming Convention).
const PixelFormatInfo kFormats[] = {
    {PixelFormat::bayer_rggb8, 0x01080009u, "BayerRG8", "bayer_rggb8"},
    {PixelFormat::mono8, 0x01080001u, "Mono8", "mono8"},
    {PixelFormat::rgb8, 0x02180014u, "RGB8", "rgb8"},
};

std::string pfnc_name(uint32_t pfnc) {
  for (const auto& f : kFormats)
    if (f.pfnc == pfnc) return f.genicam_name;
  std::ostringstream s;
  s << "pixel format 0x" << std::hex << pfnc;
  return s.str();
}

}  // namespace

const PixelFormatInfo& pixel_format_info(PixelFormat f) {
  for (const auto& i : kFormats)
    if (i.format == f) return i;
  throw std::invalid_argument(std::string("aravis_camera does not deliver pixel format ") +
                              to_string(f));
}

PixelFormat pixel_format_from_param(const std::string& name) {
  for (const auto& i : kFormats)
    if (name == i.param_name) return i.format;
  throw std::invalid_argument("unknown pixel_format '" + name + "'");
}

Image copy_checked(const RawBuffer& b, int width, int height, PixelFormat format,
                   const std::string& camera_id) {
  const PixelFormatInfo& want = pixel_format_info(format);
  const int bpp = channels(format);
  const size_t row_bytes = static_cast<size_t>(b.width) * bpp;
  const size_t stride = row_bytes + static_cast<size_t>(std::max(b.padding_x_bytes, 0));
  const size_t need = b.height > 0 ? stride * static_cast<size_t>(b.height - 1) + row_bytes : 0;
  if (b.width != width || b.height != height || b.pfnc != want.pfnc || b.data == nullptr ||
      b.size_bytes < need || need == 0) {
    std::ostringstream s;
    s << "camera '" << camera_id << "' sent a " << b.width << "x" << b.height << " "
      << pfnc_name(b.pfnc) << " buffer of " << b.size_bytes << " bytes where " << width << "x"
      << height << " " << want.genicam_name << " (" << need << " bytes) was configured";
    throw std::runtime_error(s.str());
  }
  Image img;
  img.width = width;
  img.height = height;
  img.format = format;
  img.stride_bytes = static_cast<int>(row_bytes);
  img.pixels.resize(row_bytes * static_cast<size_t>(height));
  for (int y = 0; y < height; ++y)
    std::memcpy(img.row(y), b.data + stride * static_cast<size_t>(y), row_bytes);
  return img;
}

int64_t ClockMap::to_host_ns(int64_t device_ns, int64_t host_ns) {
  if (device_ns == 0) return host_ns;
  offsets_ns_.push_back(host_ns - device_ns);
  if (offsets_ns_.size() > window_) offsets_ns_.pop_front();
  return device_ns + *std::min_element(offsets_ns_.begin(), offsets_ns_.end());
}

int64_t ClockMap::offset_ns() const {
  return offsets_ns_.empty() ? 0 : *std::min_element(offsets_ns_.begin(), offsets_ns_.end());
}

FrameGrouper::FrameGrouper(int cameras, double tolerance_s)
    : queues_(static_cast<size_t>(std::max(cameras, 0))),
      tolerance_ns_(static_cast<int64_t>(std::llround(tolerance_s * 1e9))) {
  if (cameras < 1) throw std::invalid_argument("FrameGrouper needs at least one camera");
  if (!(tolerance_s >= 0.0)) throw std::invalid_argument("FrameGrouper tolerance must be >= 0");
}

bool FrameGrouper::add(int camera, PendingFrame frame) {
  auto& q = queues_.at(static_cast<size_t>(camera));
  if (window_end_ns_ && frame.t_host_ns <= *window_end_ns_) return false;
  // Frames of one camera arrive in order; one out of order (a clock jump) would break the
  // grouping, so it is treated like a stale frame.
  if (!q.empty() && frame.t_host_ns <= q.back().t_host_ns) return false;
  q.push_back(std::move(frame));
  return true;
}

bool FrameGrouper::any() const {
  return std::any_of(queues_.begin(), queues_.end(), [](const auto& q) { return !q.empty(); });
}

bool FrameGrouper::all() const {
  return std::all_of(queues_.begin(), queues_.end(), [](const auto& q) { return !q.empty(); });
}

Group FrameGrouper::take() {
  if (!any()) throw std::logic_error("FrameGrouper::take with no frame queued");
  int64_t ref = INT64_MAX;
  for (const auto& q : queues_)
    if (!q.empty()) ref = std::min(ref, q.front().t_host_ns);
  Group g;
  g.slots.resize(queues_.size());
  g.next_frame_after_s.resize(queues_.size());
  long double sum = 0;
  int n = 0;
  for (size_t c = 0; c < queues_.size(); ++c) {
    auto& q = queues_[c];
    if (q.empty()) continue;
    const int64_t dt = q.front().t_host_ns - ref;
    if (dt <= tolerance_ns_) {
      sum += q.front().t_host_ns - ref;
      ++n;
      g.slots[c] = std::move(q.front());
      q.pop_front();
    } else {
      g.next_frame_after_s[c] = static_cast<double>(dt) * 1e-9;
    }
  }
  g.t_host_ns = ref + static_cast<int64_t>(std::llround(sum / n));
  // A frame arriving later with a time inside this set's window belongs to it: it is stale.
  window_end_ns_ = ref + tolerance_ns_;
  return g;
}

int64_t frame_index(double t_s, double fps, int64_t previous) {
  const auto k = static_cast<int64_t>(std::llround(t_s * fps));
  return std::max(k, previous + 1);
}

}  // namespace mimic::aravis
