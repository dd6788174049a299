// `sync_serial`: the synchronisation device (thesis §3.3.4, Fig. 3.8; §5.1) as an I/O source. It
// starts the device's trigger and strobe with the pipeline, stops them at its end, and emits the
// operator's input edges as I/O events (thesis Fig. 4.16) on the tracker's clock: frame k is the
// device's trigger k, so an edge in frame k at offset o is at t = k * period + o.
// `sync_frames` (sync_frames.cpp) matches the cameras' frame sets to the device's triggers.
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mimic/packets/io_event.hpp>
#include <mimic/plugin.hpp>
#include <mimic/sync_serial/link.hpp>
#include <mimic/sync_serial/serial_port.hpp>
#include <mimic/sync_serial/ticks.hpp>
#include <optional>

namespace {

namespace ss = mimic::sync_serial;

struct SyncSerialOptions {
  std::string port = "/dev/ttyACM0";
  int64_t rate_hz = 25;
  double strobe_width_s = 0.003;
  double strobe_delay_s = 0.0;
  int64_t tick_every = 1;
  double watchdog_s = 1.0;
  double debounce_s = 0.002;
  std::vector<std::string> signals = {"spray", "input1", "input2", "input3"};
  double duration_s = 0.0;
  double start_delay_s = 0.0;
  double reply_timeout_s = 0.2;
  double connect_timeout_s = 3.0;
};

class SyncSerial : public mimic::Source {
 public:
  using Options = SyncSerialOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("sync_serial")
        .doc(
            "the synchronisation device over a serial port: camera trigger and LED strobe from "
            "START to STOP, the operator's inputs as I/O events on the tracker's clock (thesis "
            "§3.3.4, §5.1)");
    s.output<mimic::IoEvent>("events", "input edges: t = frame * period + offset (s)");
    s.output<ss::SyncTicks>("ticks", "how many frames the device has triggered");
    s.bind("port", &Options::port).doc("the device's serial port (a pseudo-terminal works too)");
    s.bind("rate_hz", &Options::rate_hz).range(5, 250).unit("1/s").doc("trigger rate");
    s.bind("strobe_width_s", &Options::strobe_width_s)
        .range(0.0001, 0.02)
        .unit("s")
        .doc("LED flash per frame (at most a quarter of the period)");
    s.bind("strobe_delay_s", &Options::strobe_delay_s)
        .range(0.0, 0.02)
        .unit("s")
        .doc("flash start after the trigger; with a delay the trigger pulse lasts until then");
    s.bind("tick_every", &Options::tick_every)
        .range(0, 1000)
        .doc("frames between the device's tick reports (0: none)");
    s.bind("watchdog_s", &Options::watchdog_s)
        .range(0.1, 60.0)
        .unit("s")
        .doc("the device stops its strobe after this long without a valid line from the host");
    s.bind("debounce_s", &Options::debounce_s)
        .range(0.0, 0.05)
        .unit("s")
        .doc("an input change counts once steady this long; it is time-stamped at its start");
    s.bind("signals", &Options::signals)
        .doc("I/O signal names of inputs 0..3 (D4..D7); an empty name ignores that input");
    s.bind("duration_s", &Options::duration_s)
        .range(0.0, 1e6)
        .unit("s")
        .doc("stop after this long running (0: when the pipeline stops)");
    s.bind("start_delay_s", &Options::start_delay_s)
        .range(0.0, 60.0)
        .unit("s")
        .doc(
            "wait this long before START, so that the cameras are armed for trigger 0 (frame k "
            "of the tracker is trigger k)");
    s.bind("reply_timeout_s", &Options::reply_timeout_s)
        .range(0.01, 10.0)
        .unit("s")
        .doc("a command without a reply after this long is sent again (10 tries)");
    s.bind("connect_timeout_s", &Options::connect_timeout_s)
        .range(0.05, 60.0)
        .unit("s")
        .doc(
            "how long HELLO is repeated before the device counts as absent (opening the port "
            "resets an Arduino-class board; its bootloader takes a second or two)");
  }

  SyncSerial(const mimic::StageContext& ctx, const Options& o)
      : options_(o),
        link_(settings(o), o.port),
        t0_(std::chrono::steady_clock::now()),
        stop_(ctx.stop_requested) {
    if (o.signals.size() != 4)
      throw std::runtime_error("sync_serial: signals names inputs 0..3 and needs 4 entries, got " +
                               std::to_string(o.signals.size()));
    if (o.strobe_width_s * o.rate_hz > 0.25)
      throw std::runtime_error("sync_serial: strobe_width_s " + std::to_string(o.strobe_width_s) +
                               " s is over a quarter of the period at " +
                               std::to_string(o.rate_hz) + " Hz (the LEDs are overdriven)");
  }

  ~SyncSerial() override {
    // Never leave the strobe running: a last STOP, whatever state the session is in (the
    // device's watchdog covers the case where even this does not arrive).
    try {
      if (port_ && link_.state() != ss::LinkState::stopped) port_->write(ss::frame_line("STOP"));
    } catch (...) {
    }
  }

  // Returns once something was emitted (a tick every frame by default), so that the runtime's
  // count of produce() calls follows the frames; also when a stop is requested.
  // A hardware link has no end of its own (unless duration_s says so): a stop request ends the
  // demonstration.
  bool live() const override { return true; }

  bool produce(mimic::Emitter& out) override {
    if (!port_) port_ = std::make_unique<ss::SerialPort>(options_.port);
    const uint64_t before = emitted_;
    for (;;) {
      step(out, 0.01);
      if (options_.duration_s > 0 && link_.state() == ss::LinkState::running) {
        if (!running_since_) running_since_ = now();
        if (now() - *running_since_ >= options_.duration_s) link_.request_stop();
      }
      if (link_.state() == ss::LinkState::stopped) {
        emit_ticks(out, true);
        return false;
      }
      if (emitted_ != before || (stop_ && stop_->load())) return true;
    }
  }

  void finish(mimic::Emitter& out) override {
    if (!port_ || link_.state() == ss::LinkState::failed) return;
    if (link_.state() != ss::LinkState::stopped) {
      link_.request_stop();
      const double until = now() + 2.0;
      try {
        while (link_.state() != ss::LinkState::stopped && link_.state() != ss::LinkState::failed &&
               now() < until)
          step(out, 0.01);
      } catch (const std::exception& e) {
        out.warn(std::string("while stopping the device: ") + e.what());
      }
      if (link_.state() == ss::LinkState::stopped)
        emit_ticks(out, true);
      else
        out.warn("the device on " + options_.port +
                 " did not confirm STOP: its watchdog stops the strobe within " +
                 std::to_string(options_.watchdog_s) + " s");
    }
    const auto& c = link_.counters();
    if (c.lost_edges)
      out.warn("the device announced " + std::to_string(c.lost_edges) +
               " input edges at STOP that never arrived");
    if (c.corrupt_lines || c.resent_commands || c.overflow_reports)
      out.warn("link to " + options_.port + ": " + std::to_string(c.corrupt_lines) +
               " corrupt lines from the device, " + std::to_string(c.resent_commands) +
               " commands sent again, " + std::to_string(c.overflow_reports) + " overflow reports");
  }

 private:
  static ss::LinkSettings settings(const Options& o) {
    ss::LinkSettings s;
    s.rate_hz = static_cast<int>(o.rate_hz);
    s.strobe_width_us = static_cast<int>(std::lround(o.strobe_width_s * 1e6));
    s.strobe_delay_us = static_cast<int>(std::lround(o.strobe_delay_s * 1e6));
    s.tick_every = static_cast<int>(o.tick_every);
    s.watchdog_ms = static_cast<int>(std::lround(o.watchdog_s * 1e3));
    s.debounce_us = static_cast<int>(std::lround(o.debounce_s * 1e6));
    s.reply_timeout_s = o.reply_timeout_s;
    s.ping_interval_s = std::min(0.2, o.watchdog_s / 4);
    s.start_at_s = o.start_delay_s;
    s.connect_timeout_s = o.connect_timeout_s;
    return s;
  }

  double now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

  void step(mimic::Emitter& out, double wait_s) {
    port_->write(link_.transmit(now()));
    link_.receive(port_->read(wait_s), now());
    port_->write(link_.transmit(now()));
    if (link_.state() == ss::LinkState::failed) throw std::runtime_error(link_.error());
    const double period = link_.period_s();
    for (const auto& e : link_.take_edges()) {
      const std::string& name = options_.signals[static_cast<size_t>(e.input)];
      if (name.empty()) continue;
      mimic::IoEvent ev;
      ev.t_s = static_cast<double>(e.frame) * period + e.offset_us * 1e-6;
      ev.signal = name;
      ev.value = e.level;
      out.emit("events", mimic::Packet::make(ev, e.frame, ev.t_s));
      ++emitted_;
    }
    emit_ticks(out, false);
  }

  void emit_ticks(mimic::Emitter& out, bool final_count) {
    const int64_t n =
        final_count && link_.final_frames() ? *link_.final_frames() : link_.frames_triggered();
    if ((n == last_ticks_ || n == 0) && !final_count) return;
    if (final_count && final_sent_) return;
    last_ticks_ = n;
    final_sent_ = final_count;
    ss::SyncTicks t{n, final_count, link_.period_s()};
    out.emit("ticks", mimic::Packet::make(t, n - 1, static_cast<double>(n) * link_.period_s()));
    ++emitted_;
  }

  Options options_;
  ss::SyncLink link_;
  std::chrono::steady_clock::time_point t0_;
  std::unique_ptr<ss::SerialPort> port_;
  std::optional<double> running_since_;
  const std::atomic<bool>* stop_ = nullptr;
  uint64_t emitted_ = 0;
  int64_t last_ticks_ = -1;
  bool final_sent_ = false;
};

}  // namespace

MIMIC_PLUGIN("sync_serial", "the synchronisation device: trigger, strobe and I/O over serial") {
  registrar.add_stage<SyncSerial>();
}
