// mimic-sync-sim's command line and its input schedule, against its usage text.
#include <gtest/gtest.h>

#include <mimic/sync_sim/sim_args.hpp>

namespace {

namespace ss = mimic::sync_sim;

std::string problem(const std::vector<std::string>& args) {
  try {
    ss::parse_sim_args(args);
  } catch (const ss::UsageError& e) {
    return e.what();
  }
  return {};
}

TEST(SyncSimArgs, ReadsEveryFlag) {
  const auto a = ss::parse_sim_args({"--link", "/tmp/tty", "--truth", "t.csv", "--firmware",
                                     "f.elf", "--corrupt", "0.01", "--seed", "9", "--seconds",
                                     "2.5", "--press", "2:1.5:0.25", "--press", "0:3:1"});
  EXPECT_EQ(a.link, "/tmp/tty");
  EXPECT_EQ(a.truth, "t.csv");
  EXPECT_EQ(a.firmware, "f.elf");
  EXPECT_DOUBLE_EQ(a.corrupt, 0.01);
  EXPECT_EQ(a.seed, 9u);
  EXPECT_DOUBLE_EQ(a.seconds, 2.5);
  ASSERT_EQ(a.presses.size(), 2u);
  EXPECT_EQ(a.presses[0].input, 2);
  EXPECT_DOUBLE_EQ(a.presses[0].every_s, 1.5);
  EXPECT_DOUBLE_EQ(a.presses[0].hold_s, 0.25);
  EXPECT_EQ(a.presses[1].input, 0);
  EXPECT_TRUE(ss::parse_sim_args({}).firmware.empty());
}

TEST(SyncSimArgs, RefusesWithTheFlagNamed) {
  EXPECT_EQ(problem({"--link"}), "--link needs a value");
  EXPECT_EQ(problem({"--seed", "x"}), "--seed needs a number, got 'x'");
  EXPECT_EQ(problem({"--seconds", ""}), "--seconds needs a number, got ''");
  EXPECT_EQ(problem({"--corrupt", "1.5"}), "--corrupt is a probability 0..1");
  EXPECT_EQ(problem({"--press", "1:2"}), "--press wants INPUT:EVERY_S:HOLD_S");
  EXPECT_EQ(problem({"--press", "4:2:1"}), "--press: input 0..3, 0 < HOLD_S < EVERY_S");
  EXPECT_EQ(problem({"--press", "1:1:1"}), "--press: input 0..3, 0 < HOLD_S < EVERY_S");
  EXPECT_EQ(problem({"--press", "1:1:0"}), "--press: input 0..3, 0 < HOLD_S < EVERY_S");
  EXPECT_EQ(problem({"--baud", "9600"}), "unknown argument '--baud'");
  EXPECT_FALSE(problem({"-h"}).empty());
}

TEST(SyncSimArgs, PressIsHeldForTheLastHoldOfEveryPeriod) {
  const ss::Press p{1, 2.0, 0.5};  // held in [1.5, 2), [3.5, 4), ...
  EXPECT_FALSE(ss::press_held(p, 0.0));
  EXPECT_FALSE(ss::press_held(p, 1.49));
  EXPECT_TRUE(ss::press_held(p, 1.5));
  EXPECT_TRUE(ss::press_held(p, 1.99));
  EXPECT_FALSE(ss::press_held(p, 2.01));
  EXPECT_TRUE(ss::press_held(p, 3.75));
  // Held for hold_s / every_s of the time.
  int held = 0;
  for (int i = 0; i < 8000; ++i) held += ss::press_held(p, i * 0.001);
  EXPECT_EQ(held, 2000);
}

}  // namespace
