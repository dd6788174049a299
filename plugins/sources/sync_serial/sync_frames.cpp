// `sync_frames`: matches the cameras' frame sets to the synchronisation device's trigger count
// (frame k is trigger k since START, thesis §3.3.4), reports frames without a trigger and triggers
// without a frame, and re-times the device's I/O events onto the frames' own t_s (so a camera clock
// that drifts against the device's crystal does not shift them; thesis Fig. 4.16).
#include <algorithm>
#include <mimic/packets/frames.hpp>
#include <mimic/packets/io_event.hpp>
#include <mimic/plugin.hpp>
#include <mimic/sync_serial/frame_match.hpp>
#include <mimic/sync_serial/ticks.hpp>
#include <mimic/trajectory_io.hpp>
#include <optional>

namespace {

namespace ss = mimic::sync_serial;

struct SyncFramesOptions {
  std::optional<std::string> path;
};

class SyncFrames : public mimic::Stage {
 public:
  using Options = SyncFramesOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("sync_frames")
        .doc(
            "matches frame sets to the synchronisation device's triggers by count, reports frames "
            "without a trigger and triggers without a frame, and puts the I/O events on the "
            "frames' clock");
    s.input<mimic::FrameSet>("frames", "the cameras' frame sets (frame index = trigger count)");
    s.input<ss::SyncTicks>("ticks", "the device's trigger count (sync_serial.ticks)");
    s.optional_input<mimic::IoEvent>("events", "the device's input edges (sync_serial.events)");
    s.output<mimic::IoEvent>("events", "the same edges at the t_s of the frame they fell in");
    s.bind_path("path", &Options::path)
        .output()
        .doc("also write the re-timed events as an I/O CSV here");
  }
  SyncFrames(const mimic::StageContext&, const Options& o) : path_(o.path), matcher_(0.04) {}

  void process(const mimic::Input& in, mimic::Emitter&) override {
    if (in.packet.holds<mimic::FrameSet>()) {
      const auto& f = in.packet.get<mimic::FrameSet>();
      matcher_.frame(f.frame, f.t_s);
    } else if (in.packet.holds<ss::SyncTicks>()) {
      const auto& t = in.packet.get<ss::SyncTicks>();
      matcher_.triggers(t.frames_triggered, t.final, t.period_s);
      period_s_ = t.period_s;
    } else {
      const auto& e = in.packet.get<mimic::IoEvent>();
      events_.push_back({e, in.packet.frame()});
    }
  }

  void finish(mimic::Emitter& out) override {
    const auto r = matcher_.report();
    if (!r.final_count)
      out.warn("the device's final trigger count did not arrive; matched against its last tick (" +
               std::to_string(r.triggers) + ")");
    if (r.frames_without_tick || r.ticks_without_frame || r.frames_off_time)
      out.warn(std::to_string(r.matched) + " frames matched to device triggers; " +
               std::to_string(r.frames_without_tick) + " frames without a trigger, " +
               std::to_string(r.ticks_without_frame) + " triggers without a frame, " +
               std::to_string(r.frames_off_time) + " frames off their trigger's time");
    std::vector<mimic::IoEvent> retimed;
    for (const auto& [e, frame] : events_) {
      mimic::IoEvent x = e;
      const double offset_s = e.t_s - static_cast<double>(frame) * period_s_;
      x.t_s = matcher_.tracker_time(frame, offset_s);
      retimed.push_back(x);
    }
    std::stable_sort(retimed.begin(), retimed.end(),
                     [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    for (const auto& e : retimed) out.emit("events", mimic::Packet::make(e, -1, e.t_s));
    if (path_) mimic::write_text_file(*path_, mimic::format_io_csv(retimed));
  }

 private:
  std::optional<std::string> path_;
  ss::FrameMatcher matcher_;
  double period_s_ = 0.04;
  std::vector<std::pair<mimic::IoEvent, int64_t>> events_;
};

}  // namespace

MIMIC_PLUGIN("sync_frames", "frame sets matched to the synchronisation device's triggers") {
  registrar.add_stage<SyncFrames>();
}
