// aravis_camera: synchronised frames from real GigE Vision / USB3 Vision cameras through Aravis
// 0.8 (thesis §3.3.4 and §5.1: two 1024x768 colour cameras at 25 fps, ~3 ms exposure, triggered
// together by the synchronisation device). The Aravis side: opening and configuring the cameras,
// triggering and waiting; the grouping of frames into FrameSets and the buffer checks, on plain
// data, live in mimic/aravis_camera/frame_sync.hpp.
//
// Rules a user can rely on:
//  - Every Aravis wait has a timeout, sliced into short waits that watch the run's stop request,
//    so produce() returns within ~20 ms of a stop and never hangs.
//  - A camera's frame that misses a trigger (no frame within timeout_s, or none within
//    sync_tolerance_s of the other cameras') keeps its slot as CameraFrame ok = false with a
//    status naming the camera and the reason; it is counted and warned, never dropped silently.
//  - A camera that loses `max_consecutive_lost` frames in a row stops the run with an error
//    (a dead trigger line or cable would otherwise produce empty sets forever).
//  - Test/demo aid: Aravis's simulated camera. Device ids starting with "Fake" (Aravis's is
//    "Fake_1") enable Aravis's Fake interface; `fake: true` with no `cameras` opens `camera_count`
//    independent simulated cameras. In trigger mode the simulator fires on its own at
//    `fake_trigger_hz` (default fps); Aravis 0.8.26's simulator ignores software trigger
//    commands, so with it the software mode exercises the pacing and grouping only.
//  - A camera delivering more frames than the others (or than the trigger) has its queue
//    bounded to buffer_count; the oldest frame is discarded, counted and warned.
#include <arv.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mimic/aravis_camera/frame_sync.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/plugin.hpp>
#include <mimic/text_format.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using mimic::aravis::FrameGrouper;
using mimic::aravis::PendingFrame;

constexpr const char* kFakePrefix = "Fake";
// Longest single Aravis wait, so that a stop request is seen promptly.
constexpr auto kWaitSlice = std::chrono::milliseconds(20);

bool is_fake_id(const std::string& id) { return id.rfind(kFakePrefix, 0) == 0; }

// "a, b, c", or "none" for an empty list (device and feature lists in messages).
std::string list_or_none(const std::vector<std::string>& v) {
  return v.empty() ? "none" : mimic::join(v);
}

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

std::vector<std::string> visible_devices() {
  std::vector<std::string> ids;
  arv_update_device_list();
  for (unsigned i = 0; i < arv_get_n_devices(); ++i)
    if (const char* id = arv_get_device_id(i)) ids.emplace_back(id);
  return ids;
}

// One opened camera with its stream. Owns every Aravis object it creates.
struct Camera {
  std::string id;
  int index = 0;
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  bool acquiring = false;
  int width = 0, height = 0;
  mimic::aravis::ClockMap clock;

  Camera() = default;
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;
  ~Camera() {
    GError* e = nullptr;
    if (acquiring && camera) arv_camera_stop_acquisition(camera, &e);
    g_clear_error(&e);
    // Unreffing the stream joins its thread and frees the buffers it holds.
    if (stream) g_object_unref(stream);
    if (camera) g_object_unref(camera);
  }

  std::string name() const { return "camera '" + id + "' (index " + std::to_string(index) + ")"; }

  // Throws with the camera named when an Aravis call failed.
  void check(GError*& e, const std::string& what) const {
    if (!e) return;
    std::string msg = name() + ": " + what + ": " + e->message;
    g_clear_error(&e);
    throw std::runtime_error(msg);
  }
};

struct AravisCameraOptions {
  std::vector<std::string> cameras;
  int camera_count = 2;
  bool fake = false;
  std::optional<double> fake_trigger_hz;
  int width = 0, height = 0;
  double exposure_s = 0.003;
  std::optional<double> gain_db;
  double fps = 25.0;
  std::string trigger = "hardware";
  std::string trigger_source = "Line1";
  std::string pixel_format = "bayer_rggb8";
  double timeout_s = 1.0;
  int64_t max_frames = 0;
  double sync_tolerance_s = 0.01;
  int64_t max_consecutive_lost = 10;
  int64_t buffer_count = 16;
};

class AravisCamera : public mimic::Source {
 public:
  using Options = AravisCameraOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("aravis_camera")
        .doc(
            "synchronised frames from GigE Vision / USB3 Vision cameras through Aravis 0.8 "
            "(thesis §3.3.4, §5.1)");
    s.output<mimic::FrameSet>("frames", "one CameraFrame per camera; lost frames keep their slot");
    s.bind("cameras", &Options::cameras)
        .doc("Aravis device ids, in calibration order (empty: the first camera_count found)");
    s.bind("camera_count", &Options::camera_count)
        .range(1, 32)
        .doc("cameras to open when `cameras` is empty");
    s.bind("fake", &Options::fake)
        .doc(
            "test/demo aid: with `cameras` empty, open camera_count Aravis simulated cameras "
            "(Fake_1); ids starting with 'Fake' enable the simulator too");
    s.bind("fake_trigger_hz", &Options::fake_trigger_hz)
        .unit("1/s")
        .doc(
            "test/demo aid: rate of a simulated camera's trigger line (default: fps); Aravis "
            "0.8's simulator ignores software trigger commands and fires at this rate instead");
    s.bind("width", &Options::width)
        .range(0, 100000)
        .unit("px")
        .doc("image width (0: the camera's current)");
    s.bind("height", &Options::height)
        .range(0, 100000)
        .unit("px")
        .doc("image height (0: the camera's current)");
    s.bind("exposure_s", &Options::exposure_s)
        .range(1e-6, 10.0)
        .unit("s")
        .doc("exposure time; short so that the LEDs do not smear (thesis §5.1: ~3 ms)");
    s.bind("gain_db", &Options::gain_db).unit("dB").doc("analogue gain (unset: leave)");
    s.bind("fps", &Options::fps)
        .range(0.1, 1000.0)
        .unit("1/s")
        .doc(
            "frame rate: the free-run rate, the software trigger rate, or the expected hardware "
            "trigger rate (frame indices are trigger counts at this rate)");
    s.bind_choice("trigger", &Options::trigger, {"hardware", "software", "free_run"})
        .doc(
            "hardware: the synchronisation device triggers every camera on trigger_source; "
            "software: this stage triggers every camera each frame; free_run: unsynchronised");
    s.bind("trigger_source", &Options::trigger_source)
        .doc("hardware trigger input line (GenICam TriggerSource)");
    s.bind_choice("pixel_format", &Options::pixel_format, {"bayer_rggb8", "mono8", "rgb8"})
        .doc("camera pixel format: BayerRG8, Mono8 or RGB8");
    s.bind("timeout_s", &Options::timeout_s)
        .range(0.001, 60.0)
        .unit("s")
        .doc("longest wait for one frame");
    s.bind("max_frames", &Options::max_frames)
        .at_least(0)
        .doc("stop after this many frame sets (0: until stopped)");
    s.bind("sync_tolerance_s", &Options::sync_tolerance_s)
        .range(0.0, 1.0)
        .unit("s")
        .doc(
            "frames of different cameras within this of each other belong to one trigger; must "
            "be below half the frame period");
    s.bind("max_consecutive_lost", &Options::max_consecutive_lost)
        .at_least(0)
        .doc("a camera losing this many frames in a row stops the run with an error (0: never)");
    s.bind("buffer_count", &Options::buffer_count).range(2, 1000).doc("stream buffers per camera");
  }

  AravisCamera(const mimic::StageContext& ctx, const Options& o)
      : stop_(ctx.stop_requested),
        format_(mimic::aravis::pixel_format_from_param(o.pixel_format)),
        fps_(o.fps),
        timeout_s_(o.timeout_s),
        tolerance_s_(o.sync_tolerance_s),
        max_frames_(o.max_frames),
        max_consecutive_lost_(o.max_consecutive_lost),
        trigger_(o.trigger),
        trigger_source_(o.trigger_source),
        buffer_count_(o.buffer_count) {
    if (tolerance_s_ >= 0.5 / fps_) {
      std::ostringstream s;
      s << "aravis_camera: sync_tolerance_s " << tolerance_s_ << " s must be below half the frame "
        << "period (" << 0.5 / fps_ << " s at fps " << fps_ << "), or frames of successive "
        << "triggers could be grouped together";
      throw std::runtime_error(s.str());
    }
    std::vector<std::string> ids = o.cameras;
    const bool fake = o.fake;
    if (fake || std::any_of(ids.begin(), ids.end(), is_fake_id)) arv_enable_interface("Fake");
    const auto count = static_cast<size_t>(o.camera_count);
    if (ids.empty()) {
      if (fake) {
        // Every opening of Fake_1 is an independent simulated camera.
        ids.assign(count, "Fake_1");
      } else {
        std::vector<std::string> seen;
        for (auto& id : visible_devices())
          if (!is_fake_id(id)) seen.push_back(id);
        if (seen.empty())
          throw std::runtime_error(
              "aravis_camera: no camera found (Aravis sees no GigE Vision or USB3 Vision device; "
              "check power, cabling and the network interface, or list devices with "
              "arv-tool-0.8)");
        if (seen.size() < count)
          throw std::runtime_error("aravis_camera: camera_count is " + std::to_string(count) +
                                   " but Aravis sees only " + std::to_string(seen.size()) +
                                   " camera(s): " + list_or_none(seen));
        ids.assign(seen.begin(), seen.begin() + static_cast<long>(count));
      }
    }
    for (size_t i = 0; i < ids.size(); ++i) {
      cams_.push_back(std::make_unique<Camera>());
      open(*cams_.back(), ids[i], static_cast<int>(i), o);
    }
    grouper_ = std::make_unique<FrameGrouper>(static_cast<int>(cams_.size()), tolerance_s_);
    consecutive_lost_.assign(cams_.size(), 0);
    for (auto& c : cams_) {
      GError* e = nullptr;
      arv_camera_start_acquisition(c->camera, &e);
      c->check(e, "cannot start acquisition");
      c->acquiring = true;
    }
    next_trigger_ = Clock::now();
  }

  bool produce(mimic::Emitter& out) override {
    for (const auto& w : pending_warnings_) out.warn(w);
    pending_warnings_.clear();
    if (max_frames_ > 0 && emitted_ >= max_frames_) return false;
    if (stopping()) return false;
    if (trigger_ == "software" && !software_trigger()) return false;
    if (!wait_for_frames(out)) return false;
    emit_set(out);
    return true;
  }

  void finish(mimic::Emitter& out) override {
    if (lost_ > 0)
      out.warn("aravis_camera: " + std::to_string(lost_) + " of " +
               std::to_string(emitted_ * static_cast<int64_t>(cams_.size())) +
               " camera frames lost");
  }

 private:
  bool stopping() const { return stop_ && stop_->load(); }

  void open(Camera& c, const std::string& id, int index, const Options& o) {
    c.id = id;
    c.index = index;
    GError* e = nullptr;
    c.camera = arv_camera_new(id.c_str(), &e);
    if (!c.camera) {
      std::string why = e ? e->message : "unknown error";
      g_clear_error(&e);
      std::vector<std::string> seen = visible_devices();
      throw std::runtime_error("aravis_camera: camera '" + id + "' not found (" + why +
                               "); Aravis sees: " + list_or_none(seen));
    }
    set_region(c, o.width, o.height);
    set_pixel_format(c);
    set_exposure_and_gain(c, o);
    configure_trigger(c, o);
    arv_camera_set_acquisition_mode(c.camera, ARV_ACQUISITION_MODE_CONTINUOUS, &e);
    c.check(e, "cannot set continuous acquisition");

    const guint payload = arv_camera_get_payload(c.camera, &e);
    c.check(e, "cannot read the payload size");
    c.stream = arv_camera_create_stream(c.camera, nullptr, nullptr, &e);
    if (!c.stream) {
      if (!e) throw std::runtime_error(c.name() + ": cannot open a stream");
      c.check(e, "cannot open a stream");
    }
    for (int64_t i = 0; i < o.buffer_count; ++i)
      arv_stream_push_buffer(c.stream, arv_buffer_new_allocate(payload));
  }

  // Region: offsets 0 keep the Bayer phase RGGB of the full sensor; 0 keeps the current size.
  void set_region(Camera& c, int want_w, int want_h) {
    GError* e = nullptr;
    gint x = 0, y = 0, w = 0, h = 0;
    arv_camera_get_region(c.camera, &x, &y, &w, &h, &e);
    c.check(e, "cannot read the image region");
    if (want_w > 0 || want_h > 0) {
      arv_camera_set_region(c.camera, 0, 0, want_w > 0 ? want_w : w, want_h > 0 ? want_h : h, &e);
      c.check(e, "cannot set the image region");
      arv_camera_get_region(c.camera, &x, &y, &w, &h, &e);
      c.check(e, "cannot read the image region");
      if ((want_w > 0 && w != want_w) || (want_h > 0 && h != want_h))
        throw std::runtime_error(c.name() + " cannot deliver " + std::to_string(want_w) + "x" +
                                 std::to_string(want_h) + " images (it set " + std::to_string(w) +
                                 "x" + std::to_string(h) + ")");
    }
    c.width = w;
    c.height = h;
  }

  // The pixel format of the `pixel_format` choice, if the camera offers it.
  void set_pixel_format(Camera& c) {
    GError* e = nullptr;
    const auto& info = mimic::aravis::pixel_format_info(format_);
    guint n = 0;
    std::vector<std::string> formats = dup_strings([&](guint* count) {
      return arv_camera_dup_available_pixel_formats_as_strings(c.camera, count, &e);
    });
    c.check(e, "cannot list pixel formats");
    gint64* codes = arv_camera_dup_available_pixel_formats(c.camera, &n, &e);
    bool offered = false;
    for (guint i = 0; codes && i < n; ++i) offered |= static_cast<uint32_t>(codes[i]) == info.pfnc;
    g_free(codes);
    c.check(e, "cannot list pixel formats");
    if (!offered)
      throw std::runtime_error(c.name() + " has no " + info.genicam_name +
                               " pixel format (it offers " + list_or_none(formats) + ")");
    arv_camera_set_pixel_format(c.camera, static_cast<ArvPixelFormat>(info.pfnc), &e);
    c.check(e, std::string("cannot set pixel format ") + info.genicam_name);
  }

  // Exposure (thesis §5.1: short, so that the moving LEDs stay compact spots) and, when given,
  // the gain; automatic exposure and gain are switched off.
  void set_exposure_and_gain(Camera& c, const Options& o) {
    GError* e = nullptr;
    if (!arv_camera_is_exposure_time_available(c.camera, &e) || e) {
      g_clear_error(&e);
      throw std::runtime_error(c.name() +
                               " has no exposure time feature (ExposureTime), which "
                               "exposure_s needs");
    }
    // A camera without ExposureAuto (or GainAuto) has nothing to switch off.
    const bool exposure_auto = arv_camera_is_exposure_auto_available(c.camera, &e);
    g_clear_error(&e);
    if (exposure_auto) arv_camera_set_exposure_time_auto(c.camera, ARV_AUTO_OFF, &e);
    c.check(e, "cannot switch off automatic exposure");
    set_bounded(c, "exposure time", o.exposure_s * 1e6, 1e-6, "s",
                arv_camera_get_exposure_time_bounds, arv_camera_set_exposure_time);

    if (o.gain_db) {
      if (!arv_camera_is_gain_available(c.camera, &e) || e) {
        g_clear_error(&e);
        throw std::runtime_error(c.name() + " has no gain feature (Gain), which gain_db needs");
      }
      const bool gain_auto = arv_camera_is_gain_auto_available(c.camera, &e);
      g_clear_error(&e);
      if (gain_auto) arv_camera_set_gain_auto(c.camera, ARV_AUTO_OFF, &e);
      c.check(e, "cannot switch off automatic gain");
      set_bounded(c, "gain", *o.gain_db, 1.0, "dB", arv_camera_get_gain_bounds,
                  arv_camera_set_gain);
    }
  }

  // Sets a float feature after checking it against the camera's bounds; `scale` converts the
  // camera's unit to the parameter's for the message (exposure: us -> s).
  template <typename Bounds, typename Set>
  void set_bounded(Camera& c, const std::string& what, double value, double scale,
                   const std::string& unit, Bounds bounds, Set set) {
    GError* e = nullptr;
    double lo = 0, hi = 0;
    bounds(c.camera, &lo, &hi, &e);
    c.check(e, "cannot read the " + what + " range");
    if (value < lo || value > hi) {
      std::ostringstream s;
      s << c.name() << ": " << what << " " << value * scale << " " << unit
        << " is outside the camera's range [" << lo * scale << ", " << hi * scale << "] " << unit;
      throw std::runtime_error(s.str());
    }
    set(c.camera, value, &e);
    c.check(e, "cannot set the " + what);
  }

  void configure_trigger(Camera& c, const Options& o) {
    GError* e = nullptr;
    ArvFakeCamera* fake = nullptr;
    ArvDevice* device = arv_camera_get_device(c.camera);
    if (device && ARV_IS_FAKE_DEVICE(device))
      fake = arv_fake_device_get_fake_camera(ARV_FAKE_DEVICE(device));
    if (trigger_ == "free_run") {
      auto triggers = dup_strings(
          [&](guint* count) { return arv_camera_dup_available_triggers(c.camera, count, &e); });
      g_clear_error(&e);
      if (!triggers.empty()) {
        arv_camera_clear_triggers(c.camera, &e);
        c.check(e, "cannot switch the trigger off for free run");
      }
      if (!arv_camera_is_frame_rate_available(c.camera, &e) || e) {
        g_clear_error(&e);
        pending_warnings_.push_back("aravis_camera: " + c.name() +
                                    " has no frame rate feature; it runs at its own rate");
        return;
      }
      set_bounded(c, "frame rate", fps_, 1.0, "1/s", arv_camera_get_frame_rate_bounds,
                  arv_camera_set_frame_rate);
      return;
    }
    auto sources = dup_strings([&](guint* count) {
      return arv_camera_dup_available_trigger_sources(c.camera, count, &e);
    });
    g_clear_error(&e);
    if (sources.empty())
      throw std::runtime_error(c.name() +
                               " has no trigger (TriggerMode/TriggerSource features), "
                               "which trigger: " +
                               trigger_ + " needs");
    const std::string source = trigger_ == "software" ? "Software" : trigger_source_;
    if (std::find(sources.begin(), sources.end(), source) == sources.end())
      throw std::runtime_error(c.name() + " has no trigger source '" + source + "' (it offers " +
                               list_or_none(sources) + ")");
    if (trigger_ == "software" && !arv_camera_is_software_trigger_supported(c.camera, &e)) {
      g_clear_error(&e);
      throw std::runtime_error(c.name() + " has no software trigger (TriggerSoftware)");
    }
    arv_camera_set_trigger(c.camera, source.c_str(), &e);
    c.check(e, "cannot set trigger source " + source);
    if (fake) {
      // In trigger mode the simulator (Aravis 0.8.26) delivers a frame every 1/hz, aligned to
      // the wall clock (so several simulators fire together, like cameras on one sync line),
      // and ignores software trigger commands. Its stream thread sleeps a whole period, so
      // releasing the stream at the end waits up to one period.
      const double hz = o.fake_trigger_hz.value_or(fps_);
      if (!(hz > 0.0)) throw std::runtime_error("aravis_camera: fake_trigger_hz must be > 0");
      arv_fake_camera_set_trigger_frequency(fake, hz);
    }
  }

  // Waits until the next trigger instant (slices watch the stop request), then triggers every
  // camera, as the synchronisation device would.
  bool software_trigger() {
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps_));
    auto now = Clock::now();
    if (now - next_trigger_ > period) next_trigger_ = now;  // fell behind: do not burst
    while ((now = Clock::now()) < next_trigger_) {
      if (stopping()) return false;
      std::this_thread::sleep_for(std::min<Clock::duration>(next_trigger_ - now, kWaitSlice));
    }
    for (auto& c : cams_) {
      GError* e = nullptr;
      arv_camera_software_trigger(c->camera, &e);
      c->check(e, "software trigger failed");
    }
    next_trigger_ += period;
    return true;
  }

  // Returns the buffer to its stream whatever happens to the frame.
  struct Requeue {
    ArvStream* stream;
    ArvBuffer* buffer;
    ~Requeue() { arv_stream_push_buffer(stream, buffer); }
  };

  void take_buffer(Camera& c, ArvBuffer* buffer, mimic::Emitter& out) {
    Requeue requeue{c.stream, buffer};
    const ArvBufferStatus status = arv_buffer_get_status(buffer);
    if (status == ARV_BUFFER_STATUS_SIZE_MISMATCH) {
      GError* e = nullptr;
      const guint payload = arv_camera_get_payload(c.camera, &e);
      g_clear_error(&e);
      throw std::runtime_error(c.name() + " sent an image larger than its " +
                               std::to_string(payload) +
                               "-byte buffer (payload size changed "
                               "while acquiring?)");
    }
    const auto device_ns = static_cast<int64_t>(arv_buffer_get_timestamp(buffer));
    auto host_ns = static_cast<int64_t>(arv_buffer_get_system_timestamp(buffer));
    if (host_ns == 0) host_ns = g_get_real_time() * 1000;
    PendingFrame f;
    if (status == ARV_BUFFER_STATUS_SUCCESS) {
      size_t size = 0;
      mimic::aravis::RawBuffer raw;
      raw.data = static_cast<const uint8_t*>(arv_buffer_get_image_data(buffer, &size));
      raw.size_bytes = size;
      raw.width = arv_buffer_get_image_width(buffer);
      raw.height = arv_buffer_get_image_height(buffer);
      gint pad_x = 0, pad_y = 0;
      arv_buffer_get_image_padding(buffer, &pad_x, &pad_y);
      raw.padding_x_bytes = pad_x;
      raw.pfnc = static_cast<uint32_t>(arv_buffer_get_image_pixel_format(buffer));
      f.image = mimic::aravis::copy_checked(raw, c.width, c.height, format_, c.id);
    } else {
      f.ok = false;
      f.status = c.name() +
                 ": frame lost: incomplete (Aravis buffer status: " + buffer_status_name(status) +
                 ")";
      if (device_ns == 0) {
        // Without a timestamp the frame cannot be placed; its set reports the slot as lost.
        out.warn("aravis_camera: " + f.status + " without timestamp, discarded");
        return;
      }
    }
    f.t_host_ns = c.clock.to_host_ns(device_ns, host_ns);
    if (grouper_->queued(c.index) >= static_cast<size_t>(buffer_count_)) {
      // A camera faster than the others (or than the trigger) would grow its queue forever.
      grouper_->drop_oldest(c.index);
      ++lost_;
      out.warn("aravis_camera: " + c.name() +
               ": more frames than the other cameras or the trigger rate; oldest queued frame "
               "discarded (" +
               std::to_string(lost_) + " lost so far)");
    }
    if (!grouper_->add(c.index, std::move(f)))
      out.warn("aravis_camera: " + c.name() +
               ": a frame arrived after its set was emitted (reported lost there), discarded");
  }

  // Takes what the streams hold without waiting, at most buffer_count per camera, so that a
  // camera streaming faster than it is consumed cannot keep produce() busy forever.
  void drain(mimic::Emitter& out) {
    for (auto& c : cams_)
      for (int64_t i = 0; i < buffer_count_; ++i) {
        ArvBuffer* b = arv_stream_try_pop_buffer(c->stream);
        if (!b) break;
        take_buffer(*c, b, out);
      }
  }

  // Collects frames until every camera has one queued or the wait ends: timeout_s after the
  // start, or two frame periods after the first camera delivered (the others then missed this
  // trigger, and waiting longer would let the live cameras' frames pile up). False on a stop.
  bool wait_for_frames(mimic::Emitter& out) {
    const auto start = Clock::now();
    auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(timeout_s_));
    bool capped = false;
    waited_full_timeout_ = false;
    for (;;) {
      drain(out);
      if (grouper_->all()) return true;
      const auto now = Clock::now();
      if (grouper_->any() && !capped) {
        capped = true;
        deadline = std::min(deadline, now + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(2.0 / fps_)));
      }
      if (stopping()) return false;
      if (now >= deadline) {
        waited_full_timeout_ = !capped;
        return true;
      }
      for (auto& c : cams_)
        if (!grouper_->has(c->index)) {
          const auto slice = std::min<Clock::duration>(deadline - now, kWaitSlice);
          const auto us = std::chrono::duration_cast<std::chrono::microseconds>(slice).count();
          if (ArvBuffer* b = arv_stream_timeout_pop_buffer(
                  c->stream, static_cast<guint64>(std::max<int64_t>(us, 1))))
            take_buffer(*c, b, out);
          break;
        }
    }
  }

  void emit_set(mimic::Emitter& out) {
    mimic::FrameSet set;
    set.cameras.resize(cams_.size());
    mimic::aravis::Group g;
    if (grouper_->any()) {
      g = grouper_->take();
      // Sets lost by every camera before the first frame keep their slots at 1/fps each, so
      // that the time never runs backwards.
      if (!t0_ns_)
        t0_ns_ = g.t_host_ns - static_cast<int64_t>(std::llround((last_frame_ + 1) / fps_ * 1e9));
      set.t_s = static_cast<double>(g.t_host_ns - *t0_ns_) * 1e-9;
      set.frame = mimic::aravis::frame_index(set.t_s, fps_, last_frame_);
    } else {
      // No camera delivered: the trigger instant is unknown, so the set takes the next slot.
      g.slots.resize(cams_.size());
      g.next_frame_after_s.resize(cams_.size());
      set.frame = last_frame_ + 1;
      set.t_s = t0_ns_ ? last_t_s_ + 1.0 / fps_ : static_cast<double>(set.frame) / fps_;
    }
    std::vector<std::string> newly_lost;
    for (size_t c = 0; c < cams_.size(); ++c) {
      auto& slot = set.cameras[c];
      if (g.slots[c]) {
        slot.image = std::move(g.slots[c]->image);
        slot.ok = g.slots[c]->ok;
        slot.status = std::move(g.slots[c]->status);
      } else {
        slot.ok = false;
        std::ostringstream s;
        s << cams_[c]->name() << ": frame lost: ";
        if (g.next_frame_after_s[c])
          s << "its next frame is " << *g.next_frame_after_s[c]
            << " s after this trigger (sync_tolerance_s " << tolerance_s_ << " s): trigger missed";
        else if (waited_full_timeout_)
          s << "no frame within timeout_s " << timeout_s_ << " s";
        else
          s << "no frame within two frame periods of the other cameras' frames";
        slot.status = s.str();
      }
      if (slot.ok) {
        consecutive_lost_[c] = 0;
      } else {
        ++consecutive_lost_[c];
        ++lost_;
        newly_lost.push_back(slot.status);
      }
    }
    last_frame_ = set.frame;
    last_t_s_ = set.t_s;
    ++emitted_;
    for (const auto& s : newly_lost)
      out.warn("aravis_camera: frame " + std::to_string(set.frame) + ": " + s + " (" +
               std::to_string(lost_) + " lost so far)");
    const int64_t frame = set.frame;
    const double t_s = set.t_s;
    out.emit("frames", mimic::Packet::make(std::move(set), frame, t_s));
    for (size_t c = 0; c < cams_.size(); ++c)
      if (max_consecutive_lost_ > 0 && consecutive_lost_[c] >= max_consecutive_lost_) {
        std::string hint =
            trigger_ == "hardware"
                ? "is the synchronisation device running and wired to " + trigger_source_ + "?"
            : trigger_ == "software" ? "the camera does not answer software triggers"
                                     : "check the camera's link and power";
        throw std::runtime_error("aravis_camera: " + cams_[c]->name() + " lost " +
                                 std::to_string(consecutive_lost_[c]) +
                                 " frames in a row (max_consecutive_lost); " + hint);
      }
  }

  const std::atomic<bool>* stop_;
  mimic::PixelFormat format_;
  double fps_, timeout_s_, tolerance_s_;
  int64_t max_frames_, max_consecutive_lost_;
  std::string trigger_, trigger_source_;
  int64_t buffer_count_;
  std::vector<std::unique_ptr<Camera>> cams_;
  std::unique_ptr<FrameGrouper> grouper_;
  std::vector<int64_t> consecutive_lost_;
  std::vector<std::string> pending_warnings_;
  Clock::time_point next_trigger_;
  std::optional<int64_t> t0_ns_;
  int64_t last_frame_ = -1, emitted_ = 0, lost_ = 0;
  double last_t_s_ = 0.0;
  bool waited_full_timeout_ = false;
};

}  // namespace

MIMIC_PLUGIN("aravis_camera", "GigE Vision / USB3 Vision cameras through Aravis 0.8") {
  registrar.add_stage<AravisCamera>();
}
