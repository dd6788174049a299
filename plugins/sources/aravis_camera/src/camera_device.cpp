#include "camera_device.hpp"

#include <algorithm>
#include <mimic/text_format.hpp>
#include <sstream>
#include <stdexcept>

namespace mimic::aravis {

namespace {

constexpr const char* kFakePrefix = "Fake";

// `dup` is one of Aravis's arv_camera_dup_available_* calls (n written, then the array read:
// the call must happen before n is used, hence the callable).
template <typename Dup>
std::vector<std::string> dup_strings(Dup dup) {
  guint n = 0;
  const char** list = dup(&n);
  std::vector<std::string> out;
  if (list)
    for (guint i = 0; i < n; ++i)
      if (list[i]) out.emplace_back(list[i]);
  g_free(list);  // the array only; the strings belong to the camera (Aravis "dup" semantics)
  return out;
}

const char* buffer_status_name(ArvBufferStatus s) {
  switch (s) {
    case ARV_BUFFER_STATUS_SUCCESS:
      return "success";
    case ARV_BUFFER_STATUS_CLEARED:
      return "cleared";
    case ARV_BUFFER_STATUS_TIMEOUT:
      return "timeout before all packets arrived";
    case ARV_BUFFER_STATUS_MISSING_PACKETS:
      return "missing packets";
    case ARV_BUFFER_STATUS_WRONG_PACKET_ID:
      return "wrong packet id";
    case ARV_BUFFER_STATUS_SIZE_MISMATCH:
      return "image larger than the buffer";
    case ARV_BUFFER_STATUS_FILLING:
      return "still filling";
    case ARV_BUFFER_STATUS_ABORTED:
      return "aborted";
    default:
      return "unknown";
  }
}

void on_control_lost(ArvDevice*, gpointer flag) {
  static_cast<std::atomic<bool>*>(flag)->store(true);
}

// Returns the buffer to its stream whatever happens to the frame.
struct Requeue {
  ArvStream* stream;
  ArvBuffer* buffer;
  ~Requeue() { arv_stream_push_buffer(stream, buffer); }
};

}  // namespace

bool is_fake_id(const std::string& id) { return id.rfind(kFakePrefix, 0) == 0; }

std::string list_or_none(const std::vector<std::string>& v) {
  return v.empty() ? "none" : mimic::join(v);
}

std::vector<std::string> visible_devices() {
  std::vector<std::string> ids;
  arv_update_device_list();
  for (unsigned i = 0; i < arv_get_n_devices(); ++i)
    if (const char* id = arv_get_device_id(i)) ids.emplace_back(id);
  return ids;
}

Device::Device(const std::string& id, int index, const DeviceSettings& s,
               std::vector<std::string>& notes)
    : id_(id), index_(index), format_(s.format) {
  GError* e = nullptr;
  camera_ = arv_camera_new(id.c_str(), &e);
  if (!camera_) {
    std::string why = e ? e->message : "unknown error";
    g_clear_error(&e);
    throw std::runtime_error("aravis_camera: camera '" + id + "' not found (" + why +
                             "); Aravis sees: " + list_or_none(visible_devices()));
  }
  gige_ = arv_camera_is_gv_device(camera_);
  if (ArvDevice* device = arv_camera_get_device(camera_))
    control_lost_handler_ =
        g_signal_connect(device, "control-lost", G_CALLBACK(on_control_lost), &control_lost_);
  configure_gige(s);
  set_region(s.width, s.height);
  set_pixel_format(s.format);
  set_exposure_and_gain(s);
  configure_trigger(s, notes);
  arv_camera_set_acquisition_mode(camera_, ARV_ACQUISITION_MODE_CONTINUOUS, &e);
  check(e, "cannot set continuous acquisition");

  const guint payload = arv_camera_get_payload(camera_, &e);
  check(e, "cannot read the payload size");
  stream_ = arv_camera_create_stream(camera_, nullptr, nullptr, &e);
  if (!stream_) {
    if (!e) throw std::runtime_error(name() + ": cannot open a stream");
    check(e, "cannot open a stream");
  }
  configure_gige_stream(s);
  for (int64_t i = 0; i < s.buffer_count; ++i)
    arv_stream_push_buffer(stream_, arv_buffer_new_allocate(payload));
}

Device::~Device() {
  GError* e = nullptr;
  if (acquiring_ && camera_) arv_camera_stop_acquisition(camera_, &e);
  g_clear_error(&e);
  // Unreffing the stream joins its thread and frees the buffers it holds.
  if (stream_) g_object_unref(stream_);
  if (camera_) {
    if (ArvDevice* device = arv_camera_get_device(camera_); device && control_lost_handler_)
      g_signal_handler_disconnect(device, control_lost_handler_);
    g_object_unref(camera_);
  }
}

std::string Device::name() const {
  return "camera '" + id_ + "' (index " + std::to_string(index_) + ")";
}

void Device::check(GError*& e, const std::string& what) const {
  if (!e) return;
  std::string msg = name() + ": " + what + ": " + e->message;
  g_clear_error(&e);
  throw std::runtime_error(msg);
}

// GigE Vision transport: the packet socket (Aravis's fast path, root or CAP_NET_RAW only) and
// the packet size, before the stream exists.
void Device::configure_gige(const DeviceSettings& s) {
  if (!gige_) return;
  if (!s.packet_socket)
    arv_camera_gv_set_stream_options(camera_, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
  if (s.packet_size_bytes > 0) {
    GError* e = nullptr;
    arv_camera_gv_set_packet_size(camera_, static_cast<gint>(s.packet_size_bytes), &e);
    check(e, "cannot set the GigE Vision packet size to " + std::to_string(s.packet_size_bytes) +
                 " bytes");
  }
}

// The receiving socket's buffer, packet resend and how long an incomplete frame waits.
void Device::configure_gige_stream(const DeviceSettings& s) {
  if (!ARV_IS_GV_STREAM(stream_)) return;
  if (s.socket_buffer_bytes > 0)
    g_object_set(stream_, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_FIXED, "socket-buffer-size",
                 static_cast<gint>(s.socket_buffer_bytes), nullptr);
  else
    g_object_set(stream_, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO, nullptr);
  g_object_set(
      stream_, "packet-resend",
      s.packet_resend ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS : ARV_GV_STREAM_PACKET_RESEND_NEVER,
      nullptr);
  if (s.frame_retention_s)
    g_object_set(stream_, "frame-retention", static_cast<guint>(*s.frame_retention_s * 1e6),
                 nullptr);
}

// Region: offsets 0 keep the Bayer phase RGGB of the full sensor; 0 keeps the current size.
void Device::set_region(int want_w, int want_h) {
  GError* e = nullptr;
  gint x = 0, y = 0, w = 0, h = 0;
  arv_camera_get_region(camera_, &x, &y, &w, &h, &e);
  check(e, "cannot read the image region");
  if (want_w > 0 || want_h > 0) {
    gint max_w = 0, max_h = 0, lo = 0;
    arv_camera_get_width_bounds(camera_, &lo, &max_w, &e);
    g_clear_error(&e);
    arv_camera_get_height_bounds(camera_, &lo, &max_h, &e);
    g_clear_error(&e);
    if ((max_w > 0 && want_w > max_w) || (max_h > 0 && want_h > max_h))
      throw std::runtime_error(name() + " cannot deliver " + std::to_string(want_w) + "x" +
                               std::to_string(want_h) + " images: its sensor has " +
                               std::to_string(max_w) + "x" + std::to_string(max_h) + " pixels");
    arv_camera_set_region(camera_, 0, 0, want_w > 0 ? want_w : w, want_h > 0 ? want_h : h, &e);
    check(e, "cannot set the image region");
    arv_camera_get_region(camera_, &x, &y, &w, &h, &e);
    check(e, "cannot read the image region");
    if ((want_w > 0 && w != want_w) || (want_h > 0 && h != want_h))
      throw std::runtime_error(name() + " cannot deliver " + std::to_string(want_w) + "x" +
                               std::to_string(want_h) + " images (it set " + std::to_string(w) +
                               "x" + std::to_string(h) + ")");
  }
  width_ = w;
  height_ = h;
}

// The pixel format of the `pixel_format` choice, if the camera offers it.
void Device::set_pixel_format(PixelFormat f) {
  GError* e = nullptr;
  const auto& info = pixel_format_info(f);
  guint n = 0;
  std::vector<std::string> formats = dup_strings([&](guint* count) {
    return arv_camera_dup_available_pixel_formats_as_strings(camera_, count, &e);
  });
  check(e, "cannot list pixel formats");
  gint64* codes = arv_camera_dup_available_pixel_formats(camera_, &n, &e);
  bool offered = false;
  for (guint i = 0; codes && i < n; ++i) offered |= static_cast<uint32_t>(codes[i]) == info.pfnc;
  g_free(codes);
  check(e, "cannot list pixel formats");
  if (!offered)
    throw std::runtime_error(name() + " has no " + info.genicam_name + " pixel format (it offers " +
                             list_or_none(formats) + ")");
  arv_camera_set_pixel_format(camera_, static_cast<ArvPixelFormat>(info.pfnc), &e);
  check(e, std::string("cannot set pixel format ") + info.genicam_name);
}

// Exposure (thesis §5.1: short, so that the moving LEDs stay compact spots) and, when given,
// the gain; automatic exposure and gain are switched off.
void Device::set_exposure_and_gain(const DeviceSettings& s) {
  GError* e = nullptr;
  if (!arv_camera_is_exposure_time_available(camera_, &e) || e) {
    g_clear_error(&e);
    throw std::runtime_error(name() +
                             " has no exposure time feature (ExposureTime), which "
                             "exposure_s needs");
  }
  // A camera without ExposureAuto (or GainAuto) has nothing to switch off.
  const bool exposure_auto = arv_camera_is_exposure_auto_available(camera_, &e);
  g_clear_error(&e);
  if (exposure_auto) arv_camera_set_exposure_time_auto(camera_, ARV_AUTO_OFF, &e);
  check(e, "cannot switch off automatic exposure");
  set_bounded("exposure time", s.exposure_s * 1e6, 1e-6, "s", arv_camera_get_exposure_time_bounds,
              arv_camera_set_exposure_time);

  if (s.gain_db) {
    if (!arv_camera_is_gain_available(camera_, &e) || e) {
      g_clear_error(&e);
      throw std::runtime_error(name() + " has no gain feature (Gain), which gain_db needs");
    }
    const bool gain_auto = arv_camera_is_gain_auto_available(camera_, &e);
    g_clear_error(&e);
    if (gain_auto) arv_camera_set_gain_auto(camera_, ARV_AUTO_OFF, &e);
    check(e, "cannot switch off automatic gain");
    set_bounded("gain", *s.gain_db, 1.0, "dB", arv_camera_get_gain_bounds, arv_camera_set_gain);
  }
}

// Sets a float feature after checking it against the camera's bounds; `scale` converts the
// camera's unit to the parameter's for the message (exposure: us -> s).
template <typename Bounds, typename Set>
void Device::set_bounded(const std::string& what, double value, double scale,
                         const std::string& unit, Bounds bounds, Set set) {
  GError* e = nullptr;
  double lo = 0, hi = 0;
  bounds(camera_, &lo, &hi, &e);
  check(e, "cannot read the " + what + " range");
  if (value < lo || value > hi) {
    std::ostringstream m;
    m << name() << ": " << what << " " << value * scale << " " << unit
      << " is outside the camera's range [" << lo * scale << ", " << hi * scale << "] " << unit;
    throw std::runtime_error(m.str());
  }
  set(camera_, value, &e);
  check(e, "cannot set the " + what);
}

void Device::configure_trigger(const DeviceSettings& s, std::vector<std::string>& notes) {
  GError* e = nullptr;
  ArvFakeCamera* fake = nullptr;
  ArvDevice* device = arv_camera_get_device(camera_);
  if (device && ARV_IS_FAKE_DEVICE(device))
    fake = arv_fake_device_get_fake_camera(ARV_FAKE_DEVICE(device));
  if (s.trigger == "free_run") {
    auto triggers = dup_strings(
        [&](guint* count) { return arv_camera_dup_available_triggers(camera_, count, &e); });
    g_clear_error(&e);
    if (!triggers.empty()) {
      arv_camera_clear_triggers(camera_, &e);
      check(e, "cannot switch the trigger off for free run");
    }
    if (!arv_camera_is_frame_rate_available(camera_, &e) || e) {
      g_clear_error(&e);
      notes.push_back("aravis_camera: " + name() +
                      " has no frame rate feature; it runs at its own rate");
      return;
    }
    set_bounded("frame rate", s.fps, 1.0, "1/s", arv_camera_get_frame_rate_bounds,
                arv_camera_set_frame_rate);
    return;
  }
  auto sources = dup_strings(
      [&](guint* count) { return arv_camera_dup_available_trigger_sources(camera_, count, &e); });
  g_clear_error(&e);
  if (sources.empty())
    throw std::runtime_error(name() +
                             " has no trigger (TriggerMode/TriggerSource features), "
                             "which trigger: " +
                             s.trigger + " needs");
  const std::string source = s.trigger == "software" ? "Software" : s.trigger_source;
  if (std::find(sources.begin(), sources.end(), source) == sources.end())
    throw std::runtime_error(name() + " has no trigger source '" + source + "' (it offers " +
                             list_or_none(sources) + ")");
  if (s.trigger == "software" && !arv_camera_is_software_trigger_supported(camera_, &e)) {
    g_clear_error(&e);
    throw std::runtime_error(name() + " has no software trigger (TriggerSoftware)");
  }
  arv_camera_set_trigger(camera_, source.c_str(), &e);
  check(e, "cannot set trigger source " + source);
  if (fake) {
    // In trigger mode the in-process simulator (Aravis 0.8.26) delivers a frame every 1/hz,
    // aligned to the wall clock (so several simulators fire together, like cameras on one sync
    // line), and ignores software trigger commands. Its stream thread sleeps a whole period, so
    // releasing the stream at the end waits up to one period.
    const double hz = s.fake_trigger_hz.value_or(s.fps);
    if (!(hz > 0.0)) throw std::runtime_error("aravis_camera: fake_trigger_hz must be > 0");
    arv_fake_camera_set_trigger_frequency(fake, hz);
  }
}

void Device::start() {
  GError* e = nullptr;
  arv_camera_start_acquisition(camera_, &e);
  check(e, "cannot start acquisition");
  acquiring_ = true;
}

void Device::software_trigger() {
  GError* e = nullptr;
  arv_camera_software_trigger(camera_, &e);
  check(e, "software trigger failed");
}

ArvBuffer* Device::try_pop() { return arv_stream_try_pop_buffer(stream_); }

ArvBuffer* Device::pop(int64_t timeout_us) {
  return arv_stream_timeout_pop_buffer(stream_,
                                       static_cast<guint64>(std::max<int64_t>(timeout_us, 1)));
}

std::optional<PendingFrame> Device::take(ArvBuffer* buffer, ClockMap& clock) {
  Requeue requeue{stream_, buffer};
  const ArvBufferStatus status = arv_buffer_get_status(buffer);
  if (status == ARV_BUFFER_STATUS_SIZE_MISMATCH) {
    GError* e = nullptr;
    const guint payload = arv_camera_get_payload(camera_, &e);
    g_clear_error(&e);
    throw std::runtime_error(name() + " sent an image larger than its " + std::to_string(payload) +
                             "-byte buffer (payload size changed while acquiring?)");
  }
  const auto device_ns = static_cast<int64_t>(arv_buffer_get_timestamp(buffer));
  auto host_ns = static_cast<int64_t>(arv_buffer_get_system_timestamp(buffer));
  if (host_ns == 0) host_ns = g_get_real_time() * 1000;
  PendingFrame f;
  if (status == ARV_BUFFER_STATUS_SUCCESS) {
    size_t size = 0;
    RawBuffer raw;
    raw.data = static_cast<const uint8_t*>(arv_buffer_get_image_data(buffer, &size));
    raw.size_bytes = size;
    raw.width = arv_buffer_get_image_width(buffer);
    raw.height = arv_buffer_get_image_height(buffer);
    gint pad_x = 0, pad_y = 0;
    arv_buffer_get_image_padding(buffer, &pad_x, &pad_y);
    raw.padding_x_bytes = pad_x;
    raw.pfnc = static_cast<uint32_t>(arv_buffer_get_image_pixel_format(buffer));
    f.image = copy_checked(raw, width_, height_, format_, id_);
  } else {
    f.ok = false;
    f.status = name() +
               ": frame lost: incomplete (Aravis buffer status: " + buffer_status_name(status) +
               ")";
    // Without a timestamp the frame cannot be placed; its set reports the slot as lost.
    if (device_ns == 0) return std::nullopt;
  }
  f.t_host_ns = clock.to_host_ns(device_ns, host_ns);
  f.t_device_ns = device_ns;
  return f;
}

bool Device::answers() {
  if (control_lost_) return false;
  GError* e = nullptr;
  arv_camera_get_payload(camera_, &e);
  const bool ok = e == nullptr;
  g_clear_error(&e);
  return ok;
}

std::pair<uint64_t, uint64_t> Device::missing_and_resent_packets() const {
  guint64 resent = 0, missing = 0;
  if (stream_ && ARV_IS_GV_STREAM(stream_))
    arv_gv_stream_get_statistics(ARV_GV_STREAM(stream_), &resent, &missing);
  return {missing, resent};
}

}  // namespace mimic::aravis
