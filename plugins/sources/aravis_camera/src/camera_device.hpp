// The Aravis half of aravis_camera: one opened GigE Vision / USB3 Vision camera with its stream,
// configured for synchronised capture (thesis §3.3.4, §5.1). Private to the plugin; the plain-data
// half (grouping, buffer checks) is the public <mimic/aravis_camera/frame_sync.hpp>.
#pragma once

#include <arv.h>

#include <atomic>
#include <cstdint>
#include <mimic/aravis_camera/frame_sync.hpp>
#include <optional>
#include <string>
#include <vector>

namespace mimic::aravis {

// Device ids starting with "Fake" (Aravis's in-process simulator, "Fake_1") enable Aravis's Fake
// interface.
bool is_fake_id(const std::string& id);
// Device ids Aravis sees now (a discovery on every interface).
std::vector<std::string> visible_devices();
// "a, b, c", or "none" for an empty list.
std::string list_or_none(const std::vector<std::string>& v);

struct DeviceSettings {
  int width = 0, height = 0;  // 0: keep the camera's
  PixelFormat format = PixelFormat::bayer_rggb8;
  double exposure_s = 0.003;
  std::optional<double> gain_db;
  std::string trigger = "hardware";  // hardware | software | free_run
  std::string trigger_source = "Line1";
  double fps = 25.0;
  std::optional<double> fake_trigger_hz;  // in-process simulator only
  int64_t buffer_count = 16;
  // GigE Vision stream (ignored for other cameras); see docs/cameras.md.
  int64_t packet_size_bytes = 0;  // 0: keep the camera's
  bool packet_socket = true;
  int64_t socket_buffer_bytes = 0;  // 0: Aravis's automatic size (one payload)
  bool packet_resend = true;
  std::optional<double> frame_retention_s;
};

// Frames one camera lost, by reason.
struct LossCounts {
  int64_t slots = 0;       // frame sets this camera had a slot in
  int64_t incomplete = 0;  // a buffer came, but not whole (missing packets, timeout)
  int64_t missed = 0;      // no frame for the trigger
  int64_t discarded = 0;   // queued beyond buffer_count while the other cameras lagged
  int64_t lost() const { return incomplete + missed + discarded; }
};

class Device {
 public:
  // Opens and configures camera `id`; throws std::runtime_error naming it. Notes that are not
  // errors (a camera without a frame rate feature) go to `notes`.
  Device(const std::string& id, int index, const DeviceSettings& s,
         std::vector<std::string>& notes);
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  // "camera 'Basler-1' (index 0)"
  std::string name() const;
  const std::string& id() const { return id_; }
  int index() const { return index_; }
  int width() const { return width_; }
  int height() const { return height_; }
  bool is_gige() const { return gige_; }

  void start();
  void software_trigger();
  ArvBuffer* try_pop();
  ArvBuffer* pop(int64_t timeout_us);
  // The frame in a popped buffer, checked against the configuration, and the buffer back to the
  // stream; `clock` maps its timestamp onto the host clock. nullopt for an incomplete buffer
  // without timestamp (it cannot be placed in a set). Throws when the camera sent an image larger
  // than its buffer or of another format or size.
  std::optional<PendingFrame> take(ArvBuffer* buffer, ClockMap& clock);

  // Set by Aravis's heartbeat thread when the camera stopped answering its control channel.
  bool control_lost() const { return control_lost_.load(); }
  // Whether the camera answers a register read now (after frames stopped coming).
  bool answers();
  // GigE Vision stream statistics: packets found missing and packets resent.
  std::pair<uint64_t, uint64_t> missing_and_resent_packets() const;

  LossCounts losses;

 private:
  void check(GError*& e, const std::string& what) const;
  void set_region(int want_w, int want_h);
  void set_pixel_format(PixelFormat f);
  void set_exposure_and_gain(const DeviceSettings& s);
  void configure_trigger(const DeviceSettings& s, std::vector<std::string>& notes);
  void configure_gige(const DeviceSettings& s);
  void configure_gige_stream(const DeviceSettings& s);
  template <typename Bounds, typename Set>
  void set_bounded(const std::string& what, double value, double scale, const std::string& unit,
                   Bounds bounds, Set set);

  std::string id_;
  int index_ = 0;
  ArvCamera* camera_ = nullptr;
  ArvStream* stream_ = nullptr;
  bool acquiring_ = false, gige_ = false;
  int width_ = 0, height_ = 0;
  PixelFormat format_ = PixelFormat::bayer_rggb8;
  std::atomic<bool> control_lost_{false};
  gulong control_lost_handler_ = 0;
};

}  // namespace mimic::aravis
