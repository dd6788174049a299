// The host's side of a session with the synchronisation device, without any I/O: bytes from the
// device go in with the time they arrived, bytes for the device come out when they are due. The
// same object drives a real serial port (the `sync_serial` stage), a pseudo-terminal, or the
// simulated board directly (tests), on whatever clock the caller keeps.
//
// A session: HELLO (protocol version) -> settings -> START -> running (PING keeps the device's
// watchdog fed; edges are acknowledged in sequence) -> STOP. Every command waits for its reply and
// is sent again after `reply_timeout_s` or on a checksum error report, up to `max_tries` times.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mimic/sync_serial/protocol.hpp"

namespace mimic::sync_serial {

struct LinkSettings {
  int rate_hz = 25;
  int strobe_width_us = 3000;
  int strobe_delay_us = 0;
  int tick_every = 1;  // frames between TICK reports
  int watchdog_ms = 1000;
  int debounce_us = 2000;
  double reply_timeout_s = 0.2;
  int max_tries = 10;
  double ping_interval_s = 0.2;
  double start_at_s = 0.0;   // START waits until this time (the cameras arm meanwhile)
  double edge_wait_s = 1.0;  // after STOP, how long to wait for edges still in flight
  // HELLO is repeated for this long: opening the port resets an Arduino-class board (DTR), and
  // its bootloader runs for a second or two before the firmware answers.
  double connect_timeout_s = 3.0;
};

enum class LinkState { greeting, configuring, running, stopping, stopped, failed };

struct LinkCounters {
  uint64_t corrupt_lines = 0;     // device lines whose checksum failed
  uint64_t damaged_commands = 0;  // our lines the device reported damaged
  uint64_t resent_commands = 0;   // after a timeout or a damage report
  uint64_t duplicate_edges = 0;   // retransmissions of edges we already had
  uint64_t overflow_reports = 0;  // the device's edge queue or time stamps overflowed
  uint64_t unknown_lines = 0;     // checksum good, content not understood
  uint64_t lost_edges = 0;        // announced by STOP but not received within edge_wait_s
};

class SyncLink {
 public:
  // `device` names the port in messages ("/dev/ttyACM0").
  SyncLink(LinkSettings settings, std::string device);

  void receive(std::string_view bytes, double now_s);
  std::string transmit(double now_s);
  // Stops the device after the command in flight; state() becomes stopped on its reply.
  void request_stop();

  LinkState state() const { return state_; }
  const std::string& error() const { return error_; }
  bool ever_heard() const { return heard_; }

  // Edges in sequence order, each once.
  std::vector<DeviceEdge> take_edges();
  // Frames the device is known to have triggered since START (from ticks, pings and STOP).
  int64_t frames_triggered() const { return frames_triggered_; }
  std::optional<int64_t> final_frames() const { return final_frames_; }
  // The device's frame period: a whole number of 4 us timer ticks.
  double period_s() const;
  const LinkCounters& counters() const { return counters_; }
  // Command -> reply times (s), the latest try of each command.
  const std::vector<double>& round_trips_s() const { return round_trips_s_; }

 private:
  struct Pending {
    std::string body, command;
    double sent_s = 0;
    double first_sent_s = 0;
    int tries = 0;
  };
  void send(const std::string& body, double now_s);
  void on_line(const std::string& body, double now_s);
  void on_reply(const std::vector<std::string>& words, double now_s);
  void on_error(const std::vector<std::string>& words, const std::string& body);
  void on_edge(const DeviceEdge& e);
  void fail(const std::string& message);
  void finish_stop(double now_s);

  LinkSettings settings_;
  std::string device_;
  LinkState state_ = LinkState::greeting;
  std::string error_;
  bool heard_ = false;
  bool stop_requested_ = false;
  LineSplitter splitter_;
  std::deque<std::string> plan_;
  std::optional<Pending> pending_;
  std::string out_;
  double last_ping_s_ = -1e9;
  uint16_t next_seq_ = 1;
  bool ack_due_ = false;
  std::map<uint16_t, DeviceEdge> held_;
  std::vector<DeviceEdge> edges_;
  int64_t frames_triggered_ = 0;
  std::optional<int64_t> final_frames_;
  int64_t last_edge_seq_ = 0;
  int64_t replies_since_hello_ = 0;
  std::optional<double> stop_reply_s_;
  LinkCounters counters_;
  std::vector<double> round_trips_s_;
};

}  // namespace mimic::sync_serial
