#include "mimic/sync_serial/link.hpp"

#include <cmath>
#include <cstdio>

namespace mimic::sync_serial {

SyncLink::SyncLink(LinkSettings settings, std::string device)
    : settings_(settings), device_(std::move(device)) {
  // Small strobe and no delay first, so that no intermediate combination breaks the duty limit.
  plan_ = {"HELLO " + std::to_string(kProtocolVersion),
           "DELAY 0",
           "WIDTH 100",
           "RATE " + std::to_string(settings_.rate_hz),
           "WIDTH " + std::to_string(settings_.strobe_width_us),
           "DELAY " + std::to_string(settings_.strobe_delay_us),
           "TICKS " + std::to_string(settings_.tick_every),
           "WATCHDOG " + std::to_string(settings_.watchdog_ms),
           "DEBOUNCE " + std::to_string(settings_.debounce_us),
           "START"};
}

double SyncLink::period_s() const {
  const long ticks = std::lround(250000.0 / settings_.rate_hz);
  return static_cast<double>(ticks) * 4e-6;
}

void SyncLink::fail(const std::string& message) {
  if (state_ == LinkState::failed) return;
  state_ = LinkState::failed;
  error_ = message;
}

void SyncLink::send(const std::string& body, double now_s) {
  out_ += frame_line(body);
  const auto space = body.find(' ');
  if (pending_ && pending_->body == body) {
    ++pending_->tries;
    ++counters_.resent_commands;
  } else {
    pending_ = Pending{body, body.substr(0, space), now_s, now_s, 1};
  }
  pending_->sent_s = now_s;
}

void SyncLink::request_stop() {
  stop_requested_ = true;
  if (state_ == LinkState::greeting || state_ == LinkState::configuring) {
    // Not started: nothing to stop but make sure of it.
    plan_ = {"STOP"};
    state_ = LinkState::stopping;
  } else if (state_ == LinkState::running) {
    plan_ = {"STOP"};
    state_ = LinkState::stopping;
  }
}

std::string SyncLink::transmit(double now_s) {
  finish_stop(now_s);
  if (state_ == LinkState::failed || state_ == LinkState::stopped) {
    std::string out;
    out.swap(out_);
    return out;
  }
  if (pending_ && now_s - pending_->sent_s >= settings_.reply_timeout_s) {
    const bool greeting = pending_->command == "HELLO";
    if (greeting ? now_s - pending_->first_sent_s >= settings_.connect_timeout_s
                 : pending_->tries >= settings_.max_tries) {
      char waited[32];
      std::snprintf(waited, sizeof waited, "%.1f s", now_s - pending_->first_sent_s);
      const std::string tries = std::to_string(pending_->tries);
      fail(heard_ ? "the synchronisation device on " + device_ +
                        " stopped answering (no reply to " + pending_->command + " after " + tries +
                        " tries over " + waited + "): unplugged or hung?"
                  : "no answer from a synchronisation device on " + device_ + " (" + tries +
                        " tries of " + pending_->command + " over " + waited +
                        "): unplugged, the wrong port, or not a mimic-sync device");
    } else {
      send(pending_->body, now_s);
    }
  }
  if (!pending_ && state_ != LinkState::failed) {
    if (!plan_.empty() && !(plan_.front() == "START" && now_s < settings_.start_at_s)) {
      const std::string next = plan_.front();
      plan_.pop_front();
      send(next, now_s);
    } else if (state_ == LinkState::running && now_s - last_ping_s_ >= settings_.ping_interval_s) {
      last_ping_s_ = now_s;
      send("PING", now_s);
    }
  }
  if (ack_due_) {
    out_ += frame_line("ACK " + std::to_string(static_cast<uint16_t>(next_seq_ - 1)));
    ack_due_ = false;
  }
  std::string out;
  out.swap(out_);
  return out;
}

void SyncLink::receive(std::string_view bytes, double now_s) {
  std::vector<std::string> lines;
  splitter_.feed(bytes, lines);
  for (const auto& line : lines) {
    auto body = checked_body(line);
    if (!body) {
      ++counters_.corrupt_lines;
      continue;
    }
    heard_ = true;
    on_line(*body, now_s);
  }
  finish_stop(now_s);
}

void SyncLink::on_line(const std::string& body, double now_s) {
  const auto words = split_words(body);
  if (words.empty()) {
    ++counters_.unknown_lines;
    return;
  }
  const std::string& kind = words[0];
  if (kind == "BOOT") {
    // The firmware has just started (after the reset that opening the port causes): greet now.
    if (state_ == LinkState::greeting && pending_) pending_->sent_s = -1e9;
    if (state_ == LinkState::running || state_ == LinkState::stopping)
      fail("the synchronisation device on " + device_ +
           " restarted during the run (power or reset): its strobe is off");
  } else if (kind == "OK" || kind == "STATE") {
    on_reply(words, now_s);
  } else if (kind == "ERR") {
    on_error(words, body);
  } else if (kind == "TICK" && words.size() == 2) {
    auto f = parse_integer(words[1]);
    if (!f || *f < 0) {
      ++counters_.unknown_lines;
    } else if (state_ == LinkState::running || state_ == LinkState::stopping) {
      frames_triggered_ = std::max(frames_triggered_, *f + 1);
    }
  } else if (kind == "EDGE") {
    auto e = parse_edge(words);
    if (!e)
      ++counters_.unknown_lines;
    else
      on_edge(*e);
  } else {
    ++counters_.unknown_lines;
  }
}

void SyncLink::on_reply(const std::vector<std::string>& words, double now_s) {
  const std::string command = words[0] == "STATE" ? "QUERY" : words.size() > 1 ? words[1] : "";
  // A HELLO reply nobody here asked for: another host on the line. (A late reply to one of our
  // own repeated HELLOs comes before the reply to the next command.)
  if (command == "HELLO" && !(pending_ && pending_->command == "HELLO") &&
      state_ != LinkState::greeting && replies_since_hello_ > 0) {
    fail("another host opened a session on the synchronisation device on " + device_ +
         " (a second program on this port?): the device has stopped its strobe");
    return;
  }
  if (!pending_ || pending_->command != command) return;  // a late reply to a resent command
  round_trips_s_.push_back(now_s - pending_->sent_s);
  pending_.reset();
  replies_since_hello_ = command == "HELLO" ? 0 : replies_since_hello_ + 1;
  if (command == "HELLO") {
    if (words.size() < 3 || words[2] != std::to_string(kProtocolVersion)) {
      fail("the synchronisation device on " + device_ + " answered HELLO with another version");
      return;
    }
    state_ = stop_requested_ ? LinkState::stopping : LinkState::configuring;
  } else if (command == "START") {
    if (!stop_requested_) state_ = LinkState::running;
  } else if (command == "PING" && words.size() == 3) {
    if (auto f = parse_integer(words[2])) frames_triggered_ = std::max(frames_triggered_, *f);
  } else if (command == "STOP") {
    if (words.size() >= 3)
      if (auto f = parse_integer(words[2])) {
        final_frames_ = *f;
        frames_triggered_ = std::max(frames_triggered_, *f);
      }
    // The last edge of the run: the device sends unacknowledged edges again until we have them.
    if (words.size() >= 4)
      if (auto last = parse_integer(words[3])) last_edge_seq_ = *last;
    stop_reply_s_ = now_s;
    finish_stop(now_s);
  }
}

void SyncLink::on_error(const std::vector<std::string>& words, const std::string& body) {
  const std::string code = words.size() > 1 ? words[1] : "";
  const std::string command = words.size() > 2 ? words[2] : "";
  if (code == "checksum" || (code == "overflow" && command != "EDGE")) {
    // Our line arrived damaged: send it again now.
    ++counters_.damaged_commands;
    if (pending_) pending_->sent_s = -1e9;
    return;
  }
  if (code == "overflow") {
    ++counters_.overflow_reports;
    return;
  }
  if (code == "watchdog") {
    fail("the synchronisation device on " + device_ + " stopped its strobe: " + body.substr(4) +
         " (the host fell silent, or the link is broken)");
    return;
  }
  if (code == "version") {
    fail("the synchronisation device on " + device_ + " speaks another protocol (" + body +
         "); this mimic speaks version " + std::to_string(kProtocolVersion) +
         ": update the firmware or mimic");
    return;
  }
  if (pending_ && pending_->command == command) {
    fail("the synchronisation device on " + device_ + " refuses '" + pending_->body +
         "': " + body.substr(4));
    return;
  }
  ++counters_.unknown_lines;  // an error about a command no longer in flight
}

void SyncLink::finish_stop(double now_s) {
  if (!stop_reply_s_ || state_ == LinkState::failed) return;
  const bool complete = static_cast<int64_t>(next_seq_) - 1 >= last_edge_seq_;
  if (complete || now_s - *stop_reply_s_ > settings_.edge_wait_s) {
    if (!complete) counters_.lost_edges = static_cast<uint64_t>(last_edge_seq_ - (next_seq_ - 1));
    state_ = LinkState::stopped;
  }
}

void SyncLink::on_edge(const DeviceEdge& e) {
  const int16_t ahead = static_cast<int16_t>(e.seq - next_seq_);
  if (ahead < 0 || held_.count(e.seq)) {
    ++counters_.duplicate_edges;
    ack_due_ = next_seq_ != 1;  // our acknowledgement may have been lost
    return;
  }
  held_[e.seq] = e;
  while (held_.count(next_seq_)) {
    edges_.push_back(held_[next_seq_]);
    held_.erase(next_seq_);
    ++next_seq_;
    ack_due_ = true;
  }
}

std::vector<DeviceEdge> SyncLink::take_edges() {
  std::vector<DeviceEdge> out;
  out.swap(edges_);
  return out;
}

}  // namespace mimic::sync_serial
