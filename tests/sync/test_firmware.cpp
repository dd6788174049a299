// The firmware as it is flashed: the built ELF runs in simavr; the test is the host on its UART
// and the operator on its inputs. Every time is in simulated cycles (16 MHz).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mimic/sync_board/avr_board.hpp>
#include <mimic/sync_serial/protocol.hpp>
#include <random>
#include <set>

using mimic::sync_board::AvrBoard;
using mimic::sync_board::kCyclesPerTimerTick;
namespace ss = mimic::sync_serial;

namespace {

constexpr uint64_t kMs = 16'000;  // cycles per millisecond

// Device lines with the checksum checked (a bad one fails the test), in order.
struct Host {
  AvrBoard board;
  ss::LineSplitter splitter;
  std::vector<std::string> lines;  // checked bodies not yet consumed

  void pump() {
    std::vector<std::string> raw;
    splitter.feed(board.take_text(), raw);
    for (const auto& r : raw) {
      auto body = ss::checked_body(r);
      EXPECT_TRUE(body) << "device line with a bad checksum: " << r;
      if (body) lines.push_back(*body);
    }
  }
  void run_ms(double ms) {
    board.run_until(board.cycle() + static_cast<uint64_t>(ms * kMs));
    pump();
  }
  // Sends `body` and runs until a reply line starting with `prefix` (OK/ERR/STATE) arrives.
  std::string command(const std::string& body, double timeout_ms = 50) {
    board.send(ss::frame_line(body));
    return wait_for({"OK", "ERR", "STATE"}, timeout_ms);
  }
  std::string wait_for(const std::vector<std::string>& starts, double timeout_ms) {
    const uint64_t end = board.cycle() + static_cast<uint64_t>(timeout_ms * kMs);
    while (board.cycle() < end) {
      for (size_t i = 0; i < lines.size(); ++i)
        for (const auto& s : starts)
          if (lines[i].rfind(s, 0) == 0) {
            std::string l = lines[i];
            lines.erase(lines.begin() + static_cast<long>(i));
            return l;
          }
      run_ms(0.1);
    }
    return "(no reply)";
  }
};

}  // namespace

TEST(SyncFirmware, BootsAndGreets) {
  Host h;
  h.run_ms(5);
  ASSERT_FALSE(h.lines.empty());
  EXPECT_EQ(h.lines.front().rfind("BOOT mimic-sync 1", 0), 0u) << h.lines.front();
  EXPECT_EQ(h.command("HELLO 1"), "OK HELLO 1 1");
  EXPECT_EQ(h.command("QUERY"), "STATE 0 25 3000 0 1 1000 2000 0 1");
}

TEST(SyncFirmware, TriggerPeriodAndStrobeWidthWithinOneTick) {
  Host h;
  h.run_ms(2);
  ASSERT_EQ(h.command("HELLO 1"), "OK HELLO 1 1");
  ASSERT_EQ(h.command("START"), "OK START");
  for (int i = 0; i < 20; ++i) {  // 1 s of frames, the host pinging inside the watchdog
    h.run_ms(50);
    ASSERT_EQ(h.command("PING").rfind("OK PING", 0), 0u);
  }
  const auto& trig = h.board.trigger();
  const auto& strobe = h.board.strobe();
  ASSERT_GE(trig.size(), 40u);
  ASSERT_GE(strobe.size(), 40u);
  const int64_t period = 16'000'000 / 25;
  int64_t worst = 0, lo = INT64_MAX, hi = INT64_MIN;
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i + 2 < trig.size(); i += 2) {
    ASSERT_EQ(trig[i].level, 1);
    const int64_t p = static_cast<int64_t>(trig[i + 2].cycle - trig[i].cycle);
    EXPECT_LE(std::llabs(p - period), static_cast<int64_t>(kCyclesPerTimerTick));
    worst = std::max<int64_t>(worst, std::llabs(p - period));
    lo = std::min(lo, p);
    hi = std::max(hi, p);
    sum += static_cast<double>(p - period);
    ++n;
  }
  std::printf(
      "trigger period: %d periods, mean error %.2f cycles, worst %lld cycles, jitter "
      "(max - min) %lld cycles; one timer tick = 64 cycles\n",
      n, sum / n, static_cast<long long>(worst), static_cast<long long>(hi - lo));
  for (size_t i = 0; i + 1 < strobe.size(); i += 2) {
    ASSERT_EQ(strobe[i].level, 1);
    const int64_t w = static_cast<int64_t>(strobe[i + 1].cycle - strobe[i].cycle);
    EXPECT_LE(std::llabs(w - static_cast<int64_t>(3 * kMs)),
              static_cast<int64_t>(kCyclesPerTimerTick));
  }
}

namespace {

// Rising edges of a recorded pin.
std::vector<uint64_t> rises(const std::vector<mimic::sync_board::PinChange>& pin) {
  std::vector<uint64_t> r;
  for (const auto& c : pin)
    if (c.level == 1) r.push_back(c.cycle);
  return r;
}

void start(Host& h, const std::vector<std::string>& settings = {}) {
  h.run_ms(3);
  ASSERT_EQ(h.command("HELLO 1").rfind("OK HELLO 1 ", 0), 0u);
  for (const auto& s : settings) ASSERT_EQ(h.command(s).rfind("OK ", 0), 0u) << s;
  ASSERT_EQ(h.command("START"), "OK START");
}

}  // namespace

TEST(SyncFirmware, DelayedStrobeRisesAfterTheTrigger) {
  Host h;
  start(h, {"RATE 50", "WIDTH 2000", "DELAY 1200"});
  for (int i = 0; i < 10; ++i) {
    h.run_ms(40);
    h.command("PING");
  }
  const auto trig = rises(h.board.trigger()), strobe = rises(h.board.strobe());
  ASSERT_GE(trig.size(), 15u);
  ASSERT_GE(strobe.size(), 15u);
  // The first edge on either line after START is a trigger, and each strobe follows its trigger.
  ASSERT_LT(trig[0], strobe[0]);
  const int64_t tick = kCyclesPerTimerTick;
  for (size_t i = 0; i + 1 < std::min(trig.size(), strobe.size()); ++i) {
    EXPECT_LE(std::llabs(static_cast<int64_t>(strobe[i] - trig[i]) - 1200 * 16), tick);
    EXPECT_LE(std::llabs(static_cast<int64_t>(trig[i + 1] - trig[i]) - 16'000'000 / 50), tick);
  }
  const auto& s = h.board.strobe();
  for (size_t i = 0; i + 1 < s.size(); i += 2)
    EXPECT_LE(std::llabs(static_cast<int64_t>(s[i + 1].cycle - s[i].cycle) - 2000 * 16), tick);
}

// Inputs change at instants drawn at random (with contact bounce, and glitches shorter than the
// debounce time); each edge must come back with the frame whose trigger precedes it and the
// offset from that trigger, both measured on the simulated pins, within one timer tick.
TEST(SyncFirmware, InputEdgesCarryFrameAndOffset) {
  Host h;
  start(h, {"TICKS 0"});
  std::mt19937 rng(20261215);
  struct Truth {
    int input, level;
    uint64_t cycle;
  };
  std::vector<Truth> truth;
  int level[4] = {0, 0, 0, 0};
  std::vector<ss::DeviceEdge> got;
  std::map<int, bool> seen;
  auto collect = [&] {
    for (auto it = h.lines.begin(); it != h.lines.end();) {
      auto e = ss::parse_edge(ss::split_words(*it));
      if (e) {
        if (!seen[e->seq]) got.push_back(*e);
        seen[e->seq] = true;
        h.board.send(ss::frame_line("ACK " + std::to_string(e->seq)));
        it = h.lines.erase(it);
      } else {
        ++it;
      }
    }
  };
  for (int k = 0; k < 40; ++k) {
    h.run_ms(std::uniform_real_distribution<double>(8, 90)(rng));
    const int input = static_cast<int>(rng() % 4);
    if (rng() % 5 == 0) {  // a glitch of 0.3 ms: shorter than the 2 ms debounce, not an edge
      h.board.set_input(input, !level[input]);
      h.run_ms(0.3);
      h.board.set_input(input, level[input]);
    } else {
      level[input] = !level[input];
      h.board.set_input(input, level[input]);
      truth.push_back({input, level[input], h.board.cycle()});
      for (int b = 0; b < 3; ++b) {  // contact bounce within the first millisecond
        h.run_ms(0.15);
        h.board.set_input(input, !level[input]);
        h.run_ms(0.1);
        h.board.set_input(input, level[input]);
      }
    }
    h.command("PING");
    collect();
  }
  h.run_ms(50);
  collect();
  const auto trig = rises(h.board.trigger());
  ASSERT_EQ(got.size(), truth.size());
  double worst_us = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const auto after = std::upper_bound(trig.begin(), trig.end(), truth[i].cycle);
    ASSERT_NE(after, trig.begin());
    const int64_t frame = (after - trig.begin()) - 1;
    const double offset_us = static_cast<double>(truth[i].cycle - *(after - 1)) / 16.0;
    EXPECT_EQ(got[i].seq, i + 1);
    EXPECT_EQ(got[i].input, truth[i].input);
    EXPECT_EQ(got[i].level, truth[i].level);
    EXPECT_EQ(got[i].frame, frame) << "edge " << i;
    worst_us = std::max(worst_us, std::abs(got[i].offset_us - offset_us));
    EXPECT_LE(std::abs(got[i].offset_us - offset_us), 4.0) << "edge " << i;
  }
  std::printf("edge time stamps: %zu edges, worst error %.2f us (one timer tick: 4 us)\n",
              truth.size(), worst_us);
}

TEST(SyncFirmware, WatchdogStopsTheStrobeWhenTheHostGoesSilent) {
  Host h;
  start(h, {"WATCHDOG 300"});
  h.run_ms(100);
  ASSERT_EQ(h.command("PING").rfind("OK PING", 0), 0u);
  const uint64_t last_line = h.board.cycle();
  h.run_ms(1000);  // silence
  EXPECT_EQ(h.wait_for({"ERR watchdog"}, 1).rfind("ERR watchdog 300 ms", 0), 0u);
  ASSERT_FALSE(h.board.strobe().empty());
  EXPECT_EQ(h.board.strobe_level(), 0);
  EXPECT_EQ(h.board.trigger_level(), 0);
  // Stopped within one frame (40 ms) after the watchdog time.
  const uint64_t last_change =
      std::max(h.board.strobe().back().cycle, h.board.trigger().back().cycle);
  EXPECT_LT(last_change, last_line + (300 + 41) * kMs);
  EXPECT_GT(last_change, last_line + 250 * kMs);
  EXPECT_EQ(h.command("QUERY").rfind("STATE 0 ", 0), 0u);
}

TEST(SyncFirmware, MalformedCommandsAreAnsweredWithErrors) {
  Host h;
  start(h);
  const size_t strobes_before = h.board.strobe().size();
  h.board.send("START*0000\n");  // wrong checksum
  EXPECT_EQ(h.wait_for({"ERR"}, 20), "ERR checksum does not match the line");
  h.board.send("START\n");  // none
  EXPECT_EQ(h.wait_for({"ERR"}, 20), "ERR checksum missing or damaged");
  h.board.send(std::string(100, 'A') + "\n");
  EXPECT_EQ(h.wait_for({"ERR"}, 40), "ERR overflow line longer than 63 characters");
  h.board.send(std::string("\x01\xff\x80 junk*12G4\n"));
  EXPECT_EQ(h.wait_for({"ERR"}, 20), "ERR checksum missing or damaged");
  EXPECT_EQ(h.command("FLY 3"), "ERR syntax FLY unknown command or arguments");
  EXPECT_EQ(h.command("WIDTH 99999"), "ERR range WIDTH 100..20000 us");
  EXPECT_EQ(h.command("WIDTH abc"), "ERR syntax WIDTH needs one whole number");
  EXPECT_EQ(h.command("RATE 30"), "ERR state RATE stop first");
  EXPECT_EQ(h.command("HELLO 2"), "ERR version HELLO device speaks 1");
  // The wrong version leaves the device safe: strobe and trigger off, not running.
  EXPECT_EQ(h.board.strobe_level(), 0);
  EXPECT_EQ(h.command("QUERY").rfind("STATE 0 ", 0), 0u);
  EXPECT_GT(h.board.strobe().size(), strobes_before);  // it did run until then
  EXPECT_EQ(h.command("HELLO 1"), "OK HELLO 1 2");
  EXPECT_EQ(h.command("WIDTH 15000"),
            "ERR range WIDTH strobe over 1/4 period or into next trigger");
  EXPECT_EQ(h.command("DELAY 38000"), "ERR range DELAY 0..20000 us");
  EXPECT_EQ(h.command("RATE 251"), "ERR range RATE 5..250 Hz");
}

// A host that crashed and comes back (or a second host) says HELLO: the device stops first, then
// a fresh START counts frames from 0 again.
TEST(SyncFirmware, HostReconnectStartsAFreshSession) {
  Host h;
  start(h);
  h.run_ms(200);
  auto ping = ss::split_words(h.command("PING"));
  ASSERT_EQ(ping.size(), 3u);
  EXPECT_GE(std::stoi(ping[2]), 4);
  EXPECT_EQ(h.command("HELLO 1"), "OK HELLO 1 2");
  EXPECT_EQ(h.board.strobe_level(), 0);
  const size_t changes = h.board.trigger().size();
  h.run_ms(100);
  EXPECT_EQ(h.board.trigger().size(), changes);  // nothing fires before START
  EXPECT_EQ(h.command("PING"), "OK PING 0");
  ASSERT_EQ(h.command("START"), "OK START");
  h.run_ms(100);  // the first trigger comes one period after START (40 ms), then every 40 ms
  EXPECT_EQ(h.command("PING"), "OK PING 2");
  h.lines.clear();
  h.run_ms(45);
  EXPECT_EQ(h.wait_for({"TICK"}, 1).rfind("TICK ", 0), 0u);
  EXPECT_EQ(h.command("STOP").rfind("OK STOP ", 0), 0u);
}

// Host round trip of a command, in simulated cycles: from the first bit of `PING*XXXX\n` on the
// wire to the newline of the reply, with the device running (ticks share the line).
TEST(SyncFirmware, CommandRoundTrip) {
  Host h;
  start(h);
  std::vector<double> rt_ms;
  for (int i = 0; i < 100; ++i) {
    h.run_ms(7.3);
    h.board.take_output();
    h.lines.clear();
    const uint64_t sent = h.board.cycle();
    h.board.send(ss::frame_line("PING"));
    std::string got;
    uint64_t done = 0;
    while (!done && h.board.cycle() < sent + 50 * kMs) {
      h.board.run_until(h.board.cycle() + 160);
      for (const auto& b : h.board.take_output()) {
        got.push_back(b.byte);
        if (b.byte == '\n' && got.find("OK PING") != std::string::npos) done = b.cycle;
        if (b.byte == '\n' && !done) got.clear();
      }
    }
    ASSERT_NE(done, 0u) << "no reply to PING " << i;
    rt_ms.push_back(static_cast<double>(done - sent) / kMs);
  }
  std::sort(rt_ms.begin(), rt_ms.end());
  // Wire time alone: 10 + ~14 characters at 10 bits each, 115200 baud = ~2.1 ms.
  EXPECT_LT(rt_ms.back(), 10.0);
  std::printf("command round trip (PING, simulated): median %.2f ms, worst %.2f ms over %zu\n",
              rt_ms[rt_ms.size() / 2], rt_ms.back(), rt_ms.size());
}

// From power-on until a host says START, neither output moves: a board plugged in (or reset)
// never flashes the overdriven LEDs on its own.
TEST(SyncFirmware, OutputsStayLowUntilStart) {
  Host h;
  h.run_ms(500);
  EXPECT_TRUE(h.board.trigger().empty());
  EXPECT_TRUE(h.board.strobe().empty());
  ASSERT_EQ(h.command("HELLO 1"), "OK HELLO 1 1");
  ASSERT_EQ(h.command("RATE 50"), "OK RATE 50");
  h.run_ms(300);
  EXPECT_TRUE(h.board.strobe().empty());
}

// A host that never acknowledges: the device keeps 8 edges, repeats them, and reports the
// overflow instead of silently dropping the ninth.
TEST(SyncFirmware, UnacknowledgedEdgesOverflowWithAnError) {
  Host h;
  start(h, {"TICKS 0"});
  for (int i = 0; i < 10; ++i) {
    h.board.set_input(1, i % 2 == 0);
    h.run_ms(30);
    h.board.send(ss::frame_line("PING"));  // keeps the watchdog fed; the reply is not awaited
  }
  h.run_ms(20);
  std::set<int> seqs;
  int overflow = 0;
  for (const auto& l : h.lines) {
    if (auto e = ss::parse_edge(ss::split_words(l))) seqs.insert(e->seq);
    if (l == "ERR overflow EDGE host does not acknowledge edges") ++overflow;
  }
  EXPECT_EQ(seqs, (std::set<int>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(overflow, 2);
  // Acknowledged, the queue drains and the next edge gets the next number.
  h.board.send(ss::frame_line("ACK 8"));
  h.run_ms(5);  // the acknowledgement on the wire; repeats already under way still arrive
  h.lines.clear();
  h.board.set_input(1, true);
  h.run_ms(200);
  std::set<int> after;
  for (const auto& l : h.lines)
    if (auto e = ss::parse_edge(ss::split_words(l))) after.insert(e->seq);
  EXPECT_EQ(after, (std::set<int>{9}));
}
