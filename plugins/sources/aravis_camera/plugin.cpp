// aravis_camera: synchronised frames from real GigE Vision / USB3 Vision cameras through Aravis
// 0.8 (thesis §3.3.4 and §5.1: two 1024x768 colour cameras at 25 fps, ~3 ms exposure, triggered
// together by the synchronisation device). The stage: options, the capture loop and the frame
// sets. The cameras themselves are src/camera_device.hpp; the grouping of frames into FrameSets
// and the buffer checks, on plain data, are <mimic/aravis_camera/frame_sync.hpp>.
//
// Rules a user can rely on:
//  - Every Aravis wait has a timeout, sliced into short waits that watch the run's stop request,
//    so produce() returns within ~20 ms of a stop and never hangs.
//  - A camera's frame that misses a trigger (no frame within timeout_s, or none within
//    sync_tolerance_s of the other cameras') or arrives incomplete keeps its slot as CameraFrame
//    ok = false with a status naming the camera and the reason; it is counted per camera and
//    warned, never dropped silently. The end of the run reports each camera's losses by reason.
//  - A camera that loses `max_consecutive_lost` frames in a row, or stops answering its control
//    channel (GigE Vision heartbeat), stops the run with an error naming it; the stages after it
//    still finish, so what was tracked so far is written.
//  - With a `rig`, every camera must deliver the calibration's image size, and as many cameras
//    as it calibrates are opened.
//  - Test/demo aid: Aravis's in-process simulator. Device ids starting with "Fake" ("Fake_1")
//    enable Aravis's Fake interface; `fake: true` with no `cameras` opens `camera_count`
//    independent simulated cameras. In trigger mode the simulator fires on its own at
//    `fake_trigger_hz` (default fps); it ignores software trigger commands. The GigE simulators
//    of mimic-fake-cameras are real GigE Vision devices on loopback (docs/cameras.md).
//  - A camera delivering more frames than the others (or than the trigger) has its queue
//    bounded to buffer_count; the oldest frame is discarded, counted and warned.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mimic/aravis_camera/frame_sync.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "src/camera_device.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using mimic::aravis::Device;
using mimic::aravis::FrameGrouper;
using mimic::aravis::PendingFrame;

// Longest single Aravis wait, so that a stop request is seen promptly.
constexpr auto kWaitSlice = std::chrono::milliseconds(20);
// Losses warned one by one per camera; the rest are counted and reported at the end of the run
// (the runtime prints a stage's first 20 warnings, and the end report must be among them).
constexpr int kWarningsPerCamera = 5;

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
  int64_t packet_size_bytes = 0;
  bool packet_socket = true;
  int64_t socket_buffer_bytes = 0;
  bool packet_resend = true;
  std::optional<double> frame_retention_s;
  std::string time_origin = "first_frame";
  bool shared_clock = false;
};

void declare_transport(mimic::StageSpec& s) {
  using Options = AravisCameraOptions;
  s.bind("packet_size_bytes", &Options::packet_size_bytes)
      .range(0, 65000)
      .unit("B")
      .doc(
          "GigE Vision: GVSP packet size (0: keep the camera's); at most the link's MTU minus "
          "headers, e.g. 8000 with jumbo frames, up to 65000 on loopback");
  s.bind("packet_socket", &Options::packet_socket)
      .doc(
          "GigE Vision: receive through Aravis's packet socket when the process may (root or "
          "CAP_NET_RAW); false uses a plain UDP socket (lower latency on loopback)");
  s.bind("socket_buffer_bytes", &Options::socket_buffer_bytes)
      .at_least(0)
      .unit("B")
      .doc(
          "GigE Vision: receive socket buffer (0: one frame's payload, Aravis's automatic size; "
          "a buffer smaller than a frame loses packets)");
  s.bind("packet_resend", &Options::packet_resend)
      .doc("GigE Vision: ask the camera to resend missing packets");
  s.bind("frame_retention_s", &Options::frame_retention_s)
      .range(0.001, 10.0)
      .unit("s")
      .doc("GigE Vision: how long an incomplete frame waits for its packets (unset: Aravis's)");
}

void declare_options(mimic::StageSpec& s) {
  using Options = AravisCameraOptions;
  s.bind("cameras", &Options::cameras)
      .doc("Aravis device ids or IP addresses, in calibration order (empty: the first found)");
  s.bind("camera_count", &Options::camera_count)
      .range(1, 32)
      .doc("cameras to open when `cameras` is empty and no rig is given");
  s.optional_resource<mimic::RigCalibration>("rig").doc(
      "the rig calibration the cameras must match: its image size and camera count (unset: no "
      "check)");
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
      .doc("image width (0: the rig calibration's, or the camera's current)");
  s.bind("height", &Options::height)
      .range(0, 100000)
      .unit("px")
      .doc("image height (0: the rig calibration's, or the camera's current)");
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
  declare_transport(s);
  s.bind_choice("time_origin", &Options::time_origin, {"first_frame", "host_clock", "camera_clock"})
      .doc(
          "t of a frame set: seconds since the first set (first_frame); the trigger instant on "
          "the host's realtime clock, seconds since 1970 (host_clock), to lay a take beside "
          "other recorded streams; or the cameras' own timestamp in seconds (camera_clock, with "
          "shared_clock: PTP time, or the fake cameras' realtime)");
  s.bind("shared_clock", &Options::shared_clock)
      .doc(
          "the cameras' timestamps run on one clock (IEEE 1588 PTP, or the simulators of "
          "mimic-fake-cameras): frames are grouped by them as they are, and one offset maps them "
          "to the host clock; false: each camera's clock is mapped on its own");
}

mimic::aravis::DeviceSettings device_settings(const AravisCameraOptions& o, int width, int height) {
  mimic::aravis::DeviceSettings d;
  d.width = width;
  d.height = height;
  d.format = mimic::aravis::pixel_format_from_param(o.pixel_format);
  d.exposure_s = o.exposure_s;
  d.gain_db = o.gain_db;
  d.trigger = o.trigger;
  d.trigger_source = o.trigger_source;
  d.fps = o.fps;
  d.fake_trigger_hz = o.fake_trigger_hz;
  d.buffer_count = o.buffer_count;
  d.packet_size_bytes = o.packet_size_bytes;
  d.packet_socket = o.packet_socket;
  d.socket_buffer_bytes = o.socket_buffer_bytes;
  d.packet_resend = o.packet_resend;
  d.frame_retention_s = o.frame_retention_s;
  return d;
}

// The image size the rig calibration gives camera i.
std::pair<int, int> rig_size(const mimic::RigCalibration& rig, size_t i) {
  const auto& c = rig.cameras.at(i);
  return {c.width > 0 ? c.width : rig.image_width, c.height > 0 ? c.height : rig.image_height};
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

class AravisCamera : public mimic::Source {
 public:
  using Options = AravisCameraOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("aravis_camera")
        .doc(
            "synchronised frames from GigE Vision / USB3 Vision cameras through Aravis 0.8 "
            "(thesis §3.3.4, §5.1)");
    s.output<mimic::FrameSet>("frames", "one CameraFrame per camera; lost frames keep their slot");
    declare_options(s);
  }

  AravisCamera(const mimic::StageContext& ctx, const Options& o)
      : stop_(ctx.stop_requested),
        fps_(o.fps),
        timeout_s_(o.timeout_s),
        tolerance_s_(o.sync_tolerance_s),
        max_frames_(o.max_frames),
        max_consecutive_lost_(o.max_consecutive_lost),
        trigger_(o.trigger),
        trigger_source_(o.trigger_source),
        buffer_count_(o.buffer_count),
        host_clock_(o.time_origin == "host_clock"),
        camera_clock_(o.time_origin == "camera_clock"),
        shared_clock_(o.shared_clock) {
    if (camera_clock_ && !shared_clock_)
      throw std::runtime_error(
          "aravis_camera: time_origin camera_clock needs shared_clock: true (the cameras' "
          "timestamps are one time only when their clocks are one)");
    if (tolerance_s_ >= 0.5 / fps_) {
      std::ostringstream s;
      s << "aravis_camera: sync_tolerance_s " << tolerance_s_ << " s must be below half the frame "
        << "period (" << 0.5 / fps_ << " s at fps " << fps_ << "), or frames of successive "
        << "triggers could be grouped together";
      throw std::runtime_error(s.str());
    }
    const auto rig = ctx.optional_resource<mimic::RigCalibration>("rig");
    rig_name_ = ctx.resource_name("rig");
    const std::vector<std::string> ids = camera_ids(o, rig.get());
    for (size_t i = 0; i < ids.size(); ++i) {
      auto [w, h] = wanted_size(o, rig.get(), i);
      devices_.push_back(std::make_unique<Device>(ids[i], static_cast<int>(i),
                                                  device_settings(o, w, h), pending_warnings_));
      if (rig) check_size(*devices_.back(), *rig);
    }
    grouper_ = std::make_unique<FrameGrouper>(static_cast<int>(devices_.size()), tolerance_s_);
    // One host mapping per clock: per camera, or one for all when they share a clock.
    clocks_.resize(o.shared_clock ? 1 : devices_.size());
    consecutive_lost_.assign(devices_.size(), 0);
    warned_.assign(devices_.size(), 0);
    for (auto& d : devices_) d->start();
    next_trigger_ = Clock::now();
  }

  // Cameras have no end of their own: a stop request ends the demonstration.
  bool live() const override { return true; }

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
    for (const auto& d : devices_) {
      const auto& l = d->losses;
      const auto [missing, resent] = d->missing_and_resent_packets();
      if (l.lost() == 0 && missing == 0) continue;
      std::ostringstream s;
      s << "aravis_camera: " << d->name() << ": " << l.lost() << " of " << l.slots
        << " frames lost (" << l.incomplete << " incomplete, " << l.missed
        << " without a frame for the trigger, " << l.discarded << " discarded)";
      if (d->is_gige())
        s << "; GigE Vision: " << missing << " packets missing, " << resent << " resent";
      out.warn(s.str());
    }
  }

 private:
  bool stopping() const { return stop_ && stop_->load(); }

  // The device ids to open: `cameras`, or the first ones Aravis finds (as many as the rig
  // calibrates, or camera_count), or simulated ones.
  std::vector<std::string> camera_ids(const Options& o, const mimic::RigCalibration* rig) {
    std::vector<std::string> ids = o.cameras;
    if (o.fake || std::any_of(ids.begin(), ids.end(), mimic::aravis::is_fake_id))
      arv_enable_interface("Fake");
    const size_t count = rig ? rig->cameras.size() : static_cast<size_t>(o.camera_count);
    if (rig && !ids.empty() && ids.size() != count)
      throw std::runtime_error("aravis_camera: " + std::to_string(ids.size()) +
                               " cameras listed, but the rig calibration '" + rig_name_ + "' has " +
                               std::to_string(count));
    if (!ids.empty()) return ids;
    // Every opening of Fake_1 is an independent simulated camera.
    if (o.fake) return std::vector<std::string>(count, "Fake_1");
    std::vector<std::string> seen;
    for (auto& id : mimic::aravis::visible_devices())
      if (!mimic::aravis::is_fake_id(id)) seen.push_back(id);
    if (seen.empty())
      throw std::runtime_error(
          "aravis_camera: no camera found (Aravis sees no GigE Vision or USB3 Vision device; "
          "check power, cabling and the network interface, or list devices with "
          "arv-tool-0.8)");
    if (seen.size() < count)
      throw std::runtime_error(
          "aravis_camera: " + std::to_string(count) + " cameras wanted but Aravis sees only " +
          std::to_string(seen.size()) + " camera(s): " + mimic::aravis::list_or_none(seen));
    seen.resize(count);
    return seen;
  }

  std::pair<int, int> wanted_size(const Options& o, const mimic::RigCalibration* rig, size_t i) {
    if (!rig) return {o.width, o.height};
    const auto [w, h] = rig_size(*rig, i);
    if ((o.width > 0 && o.width != w) || (o.height > 0 && o.height != h))
      throw std::runtime_error("aravis_camera: width x height " + size_text(o.width, o.height) +
                               " differs from the " + size_text(w, h) + " of camera " +
                               std::to_string(i) + " in the rig calibration '" + rig_name_ + "'");
    return {w, h};
  }

  void check_size(const Device& d, const mimic::RigCalibration& rig) const {
    const auto [w, h] = rig_size(rig, static_cast<size_t>(d.index()));
    if (d.width() != w || d.height() != h)
      throw std::runtime_error(
          "aravis_camera: " + d.name() + " delivers " + size_text(d.width(), d.height()) +
          " images, but the rig calibration '" + rig_name_ + "' says " + size_text(w, h));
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
    for (auto& d : devices_) d->software_trigger();
    next_trigger_ += period;
    return true;
  }

  // A loss of camera c, warned while its budget lasts.
  void warn_loss(mimic::Emitter& out, size_t c, const std::string& message) {
    const int n = ++warned_[c];
    if (n <= kWarningsPerCamera)
      out.warn(message);
    else if (n == kWarningsPerCamera + 1)
      out.warn("aravis_camera: " + devices_[c]->name() +
               ": further losses are counted and reported at the end of the run");
  }

  mimic::aravis::ClockMap& clock_of(const Device& d) {
    return shared_clock_ ? clocks_[0] : clocks_[static_cast<size_t>(d.index())];
  }

  void take_buffer(Device& d, ArvBuffer* buffer, mimic::Emitter& out) {
    std::optional<PendingFrame> f = d.take(buffer, clock_of(d));
    const auto c = static_cast<size_t>(d.index());
    if (!f) {
      warn_loss(out, c,
                "aravis_camera: " + d.name() + ": incomplete frame without timestamp, discarded");
      return;
    }
    // On a shared clock the frames of one trigger carry the same timestamp: group them by it,
    // and map the set onto the host clock when it is taken (place_set), so that an offset
    // estimate that improves between two cameras' frames cannot split a trigger.
    if (shared_clock_ && f->t_device_ns != 0) f->t_host_ns = f->t_device_ns;
    if (grouper_->queued(d.index()) >= static_cast<size_t>(buffer_count_)) {
      // A camera faster than the others (or than the trigger) would grow its queue forever.
      grouper_->drop_oldest(d.index());
      ++lost_;
      ++d.losses.discarded;
      warn_loss(out, c,
                "aravis_camera: " + d.name() +
                    ": more frames than the other cameras or the trigger rate; oldest queued "
                    "frame discarded (" +
                    std::to_string(lost_) + " lost so far)");
    }
    if (!grouper_->add(d.index(), std::move(*f)))
      warn_loss(out, c,
                "aravis_camera: " + d.name() +
                    ": a frame arrived after its set was emitted (reported lost there), "
                    "discarded");
  }

  // Takes what the streams hold without waiting, at most buffer_count per camera, so that a
  // camera streaming faster than it is consumed cannot keep produce() busy forever.
  void drain(mimic::Emitter& out) {
    for (auto& d : devices_)
      for (int64_t i = 0; i < buffer_count_; ++i) {
        ArvBuffer* b = d->try_pop();
        if (!b) break;
        take_buffer(*d, b, out);
      }
  }

  // A camera that stopped answering its control channel has left the network: no point in
  // waiting for its frames.
  void check_control() const {
    for (const auto& d : devices_)
      if (d->control_lost())
        throw std::runtime_error("aravis_camera: " + d->name() +
                                 " stopped answering its control channel (GigE Vision "
                                 "heartbeat): the camera left the network (power, cable, "
                                 "switch)");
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
      check_control();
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
      for (auto& d : devices_)
        if (!grouper_->has(d->index())) {
          const auto slice = std::min<Clock::duration>(deadline - now, kWaitSlice);
          const auto us = std::chrono::duration_cast<std::chrono::microseconds>(slice).count();
          if (ArvBuffer* b = d->pop(us)) take_buffer(*d, b, out);
          break;
        }
    }
  }

  // The frame set's index and time from the group's trigger instant.
  void place_set(mimic::FrameSet& set, mimic::aravis::Group& g) {
    if (grouper_->any()) {
      g = grouper_->take();
      const int64_t t_camera_ns = g.t_host_ns;  // on a shared clock, grouped by camera time
      if (shared_clock_ && g.t_host_ns != 0) g.t_host_ns += clocks_[0].offset_ns();
      // Sets lost by every camera before the first frame keep their slots at 1/fps each, so
      // that the time never runs backwards.
      if (!t0_ns_)
        t0_ns_ = g.t_host_ns - static_cast<int64_t>(std::llround((last_frame_ + 1) / fps_ * 1e9));
      const double t_rel_s = static_cast<double>(g.t_host_ns - *t0_ns_) * 1e-9;
      set.frame = mimic::aravis::frame_index(t_rel_s, fps_, last_frame_);
      set.t_s = host_clock_     ? static_cast<double>(g.t_host_ns) * 1e-9
                : camera_clock_ ? static_cast<double>(t_camera_ns) * 1e-9
                                : t_rel_s;
    } else {
      // No camera delivered: the trigger instant is unknown, so the set takes the next slot.
      g.slots.resize(devices_.size());
      g.next_frame_after_s.resize(devices_.size());
      set.frame = last_frame_ + 1;
      if (emitted_ > 0)
        set.t_s = last_t_s_ + 1.0 / fps_;
      else
        set.t_s = host_clock_ || camera_clock_ ? static_cast<double>(g_get_real_time()) * 1e-6
                                               : static_cast<double>(set.frame) / fps_;
    }
  }

  // Why camera c has no frame in this set.
  std::string missing_status(size_t c, const mimic::aravis::Group& g) const {
    std::ostringstream s;
    s << devices_[c]->name() << ": frame lost: ";
    if (g.next_frame_after_s[c])
      s << "its next frame is " << *g.next_frame_after_s[c]
        << " s after this trigger (sync_tolerance_s " << tolerance_s_ << " s): trigger missed";
    else if (waited_full_timeout_)
      s << "no frame within timeout_s " << timeout_s_ << " s";
    else
      s << "no frame within two frame periods of the other cameras' frames";
    return s.str();
  }

  void emit_set(mimic::Emitter& out) {
    mimic::FrameSet set;
    set.cameras.resize(devices_.size());
    mimic::aravis::Group g;
    place_set(set, g);
    std::vector<std::pair<size_t, std::string>> newly_lost;
    for (size_t c = 0; c < devices_.size(); ++c) {
      auto& slot = set.cameras[c];
      auto& losses = devices_[c]->losses;
      ++losses.slots;
      if (g.slots[c]) {
        slot.image = std::move(g.slots[c]->image);
        slot.ok = g.slots[c]->ok;
        slot.status = std::move(g.slots[c]->status);
        if (!slot.ok) ++losses.incomplete;
      } else {
        slot.ok = false;
        slot.status = missing_status(c, g);
        ++losses.missed;
      }
      if (slot.ok) {
        consecutive_lost_[c] = 0;
      } else {
        ++consecutive_lost_[c];
        ++lost_;
        newly_lost.emplace_back(c, slot.status);
      }
    }
    last_frame_ = set.frame;
    last_t_s_ = set.t_s;
    ++emitted_;
    for (const auto& [c, s] : newly_lost)
      warn_loss(out, c,
                "aravis_camera: frame " + std::to_string(set.frame) + ": " + s + " (" +
                    std::to_string(lost_) + " lost so far)");
    const int64_t frame = set.frame;
    const double t_s = set.t_s;
    out.emit("frames", mimic::Packet::make(std::move(set), frame, t_s));
    check_consecutive_losses();
  }

  void check_consecutive_losses() {
    for (size_t c = 0; c < devices_.size(); ++c) {
      if (max_consecutive_lost_ <= 0 || consecutive_lost_[c] < max_consecutive_lost_) continue;
      Device& d = *devices_[c];
      std::string hint =
          !d.answers() ? "it no longer answers its control channel: the camera left the network "
                         "(power, cable, switch)"
          : trigger_ == "hardware"
              ? "is the synchronisation device running and wired to " + trigger_source_ + "?"
          : trigger_ == "software" ? "the camera does not answer software triggers"
                                   : "check the camera's link and power";
      throw std::runtime_error("aravis_camera: " + d.name() + " lost " +
                               std::to_string(consecutive_lost_[c]) +
                               " frames in a row (max_consecutive_lost); " + hint);
    }
  }

  const std::atomic<bool>* stop_;
  double fps_, timeout_s_, tolerance_s_;
  int64_t max_frames_, max_consecutive_lost_;
  std::string trigger_, trigger_source_;
  int64_t buffer_count_;
  bool host_clock_ = false, camera_clock_ = false, shared_clock_ = false;
  std::string rig_name_;
  std::vector<std::unique_ptr<Device>> devices_;
  std::unique_ptr<FrameGrouper> grouper_;
  std::vector<mimic::aravis::ClockMap> clocks_;
  std::vector<int64_t> consecutive_lost_;
  std::vector<int> warned_;  // loss warnings given, per camera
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
