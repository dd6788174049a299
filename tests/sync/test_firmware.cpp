// The firmware as it is flashed: the built ELF runs in simavr; the test is the host on its UART
// and the operator on its inputs. Every time is in simulated cycles (16 MHz).
#include <gtest/gtest.h>

#include <mimic/sync_board/avr_board.hpp>
#include <mimic/sync_serial/protocol.hpp>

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
  const uint64_t period = 16'000'000 / 25;
  for (size_t i = 0; i + 2 < trig.size(); i += 2) {
    ASSERT_EQ(trig[i].level, 1);
    const int64_t p = static_cast<int64_t>(trig[i + 2].cycle - trig[i].cycle);
    EXPECT_LE(std::llabs(p - static_cast<int64_t>(period)),
              static_cast<int64_t>(kCyclesPerTimerTick));
  }
  for (size_t i = 0; i + 1 < strobe.size(); i += 2) {
    ASSERT_EQ(strobe[i].level, 1);
    const int64_t w = static_cast<int64_t>(strobe[i + 1].cycle - strobe[i].cycle);
    EXPECT_LE(std::llabs(w - static_cast<int64_t>(3 * kMs)),
              static_cast<int64_t>(kCyclesPerTimerTick));
  }
}
