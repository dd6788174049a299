// The host link against the built firmware in simavr, on the simulated clock: a long run on a
// noisy cable (1 % of the bytes in each direction replaced), the operator's inputs switching at
// random instants. Ground truth is the simulated board itself: its trigger pin and the instants
// the test switched the inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mimic/sync_board/avr_board.hpp>
#include <mimic/sync_serial/link.hpp>
#include <random>

using mimic::sync_board::AvrBoard;
namespace ss = mimic::sync_serial;

namespace {

struct Truth {
  int input, level;
  uint64_t cycle;
};

struct LinkRun {
  AvrBoard board;
  ss::SyncLink link;
  std::vector<Truth> truth;
  std::vector<ss::DeviceEdge> edges;
  int64_t worst_lag_frames = 0;
  int64_t ahead = 0;  // host counts beyond the pin: must stay 0

  explicit LinkRun(ss::LinkSettings s) : link(s, "simulated board") {}
  double now_s() const { return static_cast<double>(board.cycle()) / 16e6; }
  // Rising edges of the trigger pin so far, counted as the record grows.
  int64_t rises() {
    const auto& pin = board.trigger();
    for (; counted_ < pin.size(); ++counted_)
      if (pin[counted_].level == 1) ++rises_;
    return rises_;
  }
  size_t counted_ = 0;
  int64_t rises_ = 0;
  void step(double ms) {
    board.send(link.transmit(now_s()));
    board.run_until(board.cycle() + static_cast<uint64_t>(ms * 16000));
    std::string bytes;
    for (const auto& b : board.take_output()) bytes.push_back(b.byte);
    link.receive(bytes, now_s());
    for (const auto& e : link.take_edges()) edges.push_back(e);
  }
};

}  // namespace

TEST(SyncLinkSim, NoisyCableTenMinutesNothingMismatched) {
  const char* env = std::getenv("MIMIC_SYNC_SIM_SECONDS");  // the figure uses the full 600 s
  const double seconds = env ? std::atof(env) : 600.0;
  LinkRun r(ss::LinkSettings{});
  r.board.corrupt_bytes(0.01, 7);
  std::mt19937 rng(99);
  int level[4] = {};
  double next_toggle_s = 0.5;
  while (r.now_s() < seconds) {
    r.step(1.0);
    ASSERT_NE(r.link.state(), ss::LinkState::failed) << r.link.error();
    if (r.link.state() != ss::LinkState::running) continue;
    // The host never counts a frame the pin has not triggered.
    const int64_t rises = r.rises();
    r.ahead = std::max(r.ahead, r.link.frames_triggered() - rises);
    r.worst_lag_frames = std::max(r.worst_lag_frames, rises - r.link.frames_triggered());
    if (r.now_s() >= next_toggle_s && r.now_s() < seconds - 0.05) {
      const int input = static_cast<int>(rng() % 4);
      r.board.run_until(r.board.cycle() + rng() % 16000);  // anywhere in the millisecond
      level[input] = !level[input];
      r.board.set_input(input, level[input]);
      r.truth.push_back({input, level[input], r.board.cycle()});
      next_toggle_s = r.now_s() + std::uniform_real_distribution<double>(0.05, 2.0)(rng);
    }
  }
  r.link.request_stop();
  for (int i = 0; i < 3000 && r.link.state() != ss::LinkState::stopped; ++i) {
    r.step(1.0);
    ASSERT_NE(r.link.state(), ss::LinkState::failed) << r.link.error();
  }
  ASSERT_EQ(r.link.state(), ss::LinkState::stopped);
  const int64_t rises = r.rises();
  ASSERT_TRUE(r.link.final_frames());
  EXPECT_EQ(*r.link.final_frames(), rises);
  EXPECT_EQ(r.link.counters().lost_edges, 0u);
  EXPECT_EQ(r.ahead, 0);

  // Every edge once, in order, with the frame whose trigger precedes it and the offset from it.
  std::vector<uint64_t> trig;
  for (const auto& c : r.board.trigger())
    if (c.level == 1) trig.push_back(c.cycle);
  ASSERT_FALSE(r.truth.empty()) << "no input edge in " << seconds << " s: nothing to compare";
  ASSERT_EQ(r.edges.size(), r.truth.size());
  int mismatched = 0;
  double worst_us = 0;
  for (size_t i = 0; i < r.truth.size(); ++i) {
    const auto after = std::upper_bound(trig.begin(), trig.end(), r.truth[i].cycle);
    const int64_t frame = (after - trig.begin()) - 1;
    // Before the first trigger the device counts from where frame -1's trigger would have been.
    const double trigger_cycle = frame < 0 ? static_cast<double>(trig[0]) - 16e6 * r.link.period_s()
                                           : static_cast<double>(*(after - 1));
    const double offset_us = (static_cast<double>(r.truth[i].cycle) - trigger_cycle) / 16.0;
    const auto& e = r.edges[i];
    // The error is that of the instant (frame's trigger + offset), so that an edge within a tick
    // of a trigger may fall on either side of it; the frame must match everywhere else.
    const double device_cycle =
        (e.frame >= 0 && e.frame < static_cast<int64_t>(trig.size())
             ? static_cast<double>(trig[static_cast<size_t>(e.frame)])
             : static_cast<double>(trig[0]) +
                   16e6 * r.link.period_s() * static_cast<double>(e.frame)) +
        16.0 * e.offset_us;
    const double err = std::abs(device_cycle - static_cast<double>(r.truth[i].cycle)) / 16.0;
    const bool at_boundary = std::min(offset_us, 1e6 * r.link.period_s() - offset_us) <= 4.0;
    worst_us = std::max(worst_us, err);
    if (e.input != r.truth[i].input || e.level != r.truth[i].level ||
        (e.frame != frame && !at_boundary) || err > 4.0) {
      ++mismatched;
      std::printf("mismatch %zu: input %d/%d level %d/%d frame %lld/%lld offset %u/%.1f us\n", i,
                  e.input, r.truth[i].input, e.level, r.truth[i].level,
                  static_cast<long long>(e.frame), static_cast<long long>(frame), e.offset_us,
                  offset_us);
    }
  }
  EXPECT_EQ(mismatched, 0);
  // The outputs under the load of the whole run (serial traffic both ways, input edges): every
  // period and every strobe within one timer tick of nominal.
  const int64_t period = 16'000'000 / 25, width = 3 * 16'000;
  int64_t worst_period = 0, worst_width = 0, lo = INT64_MAX, hi = INT64_MIN;
  for (size_t i = 1; i < trig.size(); ++i) {
    const int64_t p = static_cast<int64_t>(trig[i] - trig[i - 1]);
    worst_period = std::max<int64_t>(worst_period, std::llabs(p - period));
    lo = std::min(lo, p);
    hi = std::max(hi, p);
  }
  const auto& strobe = r.board.strobe();
  for (size_t i = 0; i + 1 < strobe.size(); i += 2)
    worst_width = std::max<int64_t>(
        worst_width,
        std::llabs(static_cast<int64_t>(strobe[i + 1].cycle - strobe[i].cycle) - width));
  EXPECT_LE(worst_period, 64);
  EXPECT_LE(worst_width, 64);
  std::printf(
      "outputs under load: %zu periods, worst period error %lld cycles, jitter (max - min) "
      "%lld cycles, worst strobe width error %lld cycles (one tick = 64 cycles)\n",
      trig.size() - 1, static_cast<long long>(worst_period), static_cast<long long>(hi - lo),
      static_cast<long long>(worst_width));
  const auto& c = r.link.counters();
  EXPECT_GT(c.corrupt_lines, 0u);
  std::printf(
      "noisy cable, %.0f s simulated: %lld triggers on the pin, device's count %lld, host never "
      "ahead, at most %lld frames behind; %zu edges, %d mismatched, worst offset error %.2f us; "
      "%llu bytes corrupted, %llu corrupt device lines counted, %llu damaged commands reported "
      "by the device, %llu commands resent, %llu duplicate edges dropped\n",
      seconds, static_cast<long long>(rises), static_cast<long long>(*r.link.final_frames()),
      static_cast<long long>(r.worst_lag_frames), r.edges.size(), mismatched, worst_us,
      static_cast<unsigned long long>(r.board.corrupted_bytes()),
      static_cast<unsigned long long>(c.corrupt_lines),
      static_cast<unsigned long long>(c.damaged_commands),
      static_cast<unsigned long long>(c.resent_commands),
      static_cast<unsigned long long>(c.duplicate_edges));
}

// A host that freezes (no line for longer than the watchdog): the device stops its strobe, and the
// host, when it comes back, stops with the device's reason.
TEST(SyncLinkSim, FrozenHostGetsTheWatchdogsReason) {
  ss::LinkSettings s;
  s.watchdog_ms = 300;
  LinkRun r(s);
  while (r.link.state() != ss::LinkState::running && r.now_s() < 2) r.step(1.0);
  ASSERT_EQ(r.link.state(), ss::LinkState::running);
  r.step(100);
  r.board.run_until(r.board.cycle() + 600 * 16000);  // 600 ms without the host
  EXPECT_EQ(r.board.strobe_level(), 0);
  const uint64_t stopped = r.board.strobe().back().cycle;
  r.step(1.0);
  ASSERT_EQ(r.link.state(), ss::LinkState::failed);
  EXPECT_NE(r.link.error().find("stopped its strobe: watchdog 300 ms without a valid line"),
            std::string::npos)
      << r.link.error();
  r.board.run_until(r.board.cycle() + 200 * 16000);
  EXPECT_EQ(r.board.strobe().back().cycle, stopped);  // and it stays off
}

// Two hosts on one device (a second program reaching the same board): the second one's HELLO
// stops the strobe, and the first is told another host took over.
TEST(SyncLinkSim, SecondHostIsReportedToTheFirst) {
  LinkRun r{ss::LinkSettings{}};
  while (r.link.state() != ss::LinkState::running && r.now_s() < 2) r.step(1.0);
  ASSERT_EQ(r.link.state(), ss::LinkState::running);
  r.step(200);
  ss::SyncLink second(ss::LinkSettings{}, "simulated board");
  r.board.send(second.transmit(r.now_s()));  // its HELLO
  for (int i = 0; i < 20 && r.link.state() != ss::LinkState::failed; ++i) r.step(1.0);
  ASSERT_EQ(r.link.state(), ss::LinkState::failed);
  EXPECT_NE(r.link.error().find("another host opened a session"), std::string::npos)
      << r.link.error();
  EXPECT_EQ(r.board.strobe_level(), 0);
}

// The device resets in the middle of a run (power dip): its BOOT line ends the run clearly.
TEST(SyncLinkSim, DeviceResetDuringTheRunIsReported) {
  ss::SyncLink link(ss::LinkSettings{}, "/dev/ttyACM0");
  link.receive(ss::frame_line("OK HELLO 1 7"), 0.0);  // before our HELLO: stale, ignored
  std::string out = link.transmit(0.0);
  ASSERT_EQ(out, ss::frame_line("HELLO 1"));
  link.receive(ss::frame_line("OK HELLO 1 1"), 0.01);
  const char* replies[] = {"OK DELAY 0",       "OK WIDTH 100",     "OK RATE 25",
                           "OK WIDTH 3000",    "OK DELAY 0",       "OK TICKS 1",
                           "OK WATCHDOG 1000", "OK DEBOUNCE 2000", "OK START"};
  double t = 0.02;
  for (const char* reply : replies) {
    link.transmit(t);
    link.receive(ss::frame_line(reply), t + 0.001);
    t += 0.01;
  }
  ASSERT_EQ(link.state(), ss::LinkState::running);
  link.receive(ss::frame_line("TICK 4"), t);
  EXPECT_EQ(link.frames_triggered(), 5);
  link.receive(ss::frame_line("BOOT mimic-sync 1 4"), t + 0.01);
  ASSERT_EQ(link.state(), ss::LinkState::failed);
  EXPECT_NE(link.error().find("restarted during the run"), std::string::npos) << link.error();
}
