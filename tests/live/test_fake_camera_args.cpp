// mimic-fake-cameras' command line and the server options it asks for, against its usage text.
#include <gtest/gtest.h>

#include <mimic/fake_cameras/tool_args.hpp>

namespace {

namespace fc = mimic::fake_cameras;

std::string problem(const std::vector<std::string>& args) {
  try {
    fc::parse_tool_args(args);
  } catch (const fc::UsageError& e) {
    return e.what();
  }
  return {};
}

const std::vector<std::string> kNeeded = {"--rig", "r.yaml", "--marker", "m.yaml"};

std::vector<std::string> with(std::vector<std::string> more) {
  std::vector<std::string> a = kNeeded;
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

TEST(FakeCameraArgs, ReadsEveryFlag) {
  const auto a = fc::parse_tool_args(
      with({"--cameras",       "3",     "--address",      "auto",  "--scenario",    "still",
            "--seed",          "7",     "--pixel-format", "rgb8",  "--packet-loss", "0.25",
            "--truth",         "t.csv", "--remove",       "1@2.5", "--duration",    "4",
            "--serial-prefix", "X",     "--software-fps", "30",    "--sensor",      "640x480"}));
  EXPECT_EQ(a.rig, "r.yaml");
  EXPECT_EQ(a.marker, "m.yaml");
  EXPECT_EQ(a.cameras, 3);
  EXPECT_EQ(a.address, "auto");
  EXPECT_EQ(a.scenario, "still");
  EXPECT_EQ(a.seed, 7);
  EXPECT_EQ(a.pixel_format, "rgb8");
  EXPECT_DOUBLE_EQ(a.packet_loss, 0.25);
  EXPECT_EQ(a.truth, "t.csv");
  ASSERT_TRUE(a.remove);
  EXPECT_EQ(a.remove->first, 1);
  EXPECT_DOUBLE_EQ(a.remove->second, 2.5);
  EXPECT_DOUBLE_EQ(a.duration_s, 4);
  EXPECT_EQ(a.serial_prefix, "X");
  EXPECT_DOUBLE_EQ(a.software_fps, 30);
  ASSERT_TRUE(a.sensor);
  EXPECT_EQ(*a.sensor, std::make_pair(640, 480));
}

TEST(FakeCameraArgs, RefusesWithTheFlagNamed) {
  EXPECT_EQ(problem({"--rig", "r.yaml"}), "--rig and --marker are required");
  EXPECT_EQ(problem(with({"--cameras"})), "--cameras needs a value");
  EXPECT_EQ(problem(with({"--seed", "1x"})), "--seed needs a number, got '1x'");
  EXPECT_EQ(problem(with({"--sensor", "640"})), "--sensor needs WIDTHxHEIGHT, got '640'");
  EXPECT_EQ(problem(with({"--sensor", "0x480"})), "--sensor needs sizes >= 1");
  EXPECT_EQ(problem(with({"--remove", "1"})), "--remove needs CAMERA@SECONDS, got '1'");
  EXPECT_EQ(problem(with({"--remove", "-1@2"})),
            "--remove needs a camera index >= 0 and seconds >= 0");
  EXPECT_EQ(problem(with({"--pixel-format", "mono8"})),
            "--pixel-format is bayer_rggb8 or rgb8, not 'mono8'");
  EXPECT_EQ(problem(with({"--packet-loss", "1.5"})), "--packet-loss is a ratio in [0, 1]");
  EXPECT_EQ(problem(with({"--software-fps", "0"})), "--software-fps must be > 0");
  EXPECT_EQ(problem(with({"--colour", "red"})), "unknown option '--colour'");
  EXPECT_FALSE(problem({"--help"}).empty());
}

TEST(FakeCameraArgs, ServerOptionsDefaultToTheRig) {
  mimic::RigCalibration rig;
  rig.image_width = 800;
  rig.image_height = 600;
  rig.cameras.resize(4);
  fc::ToolArgs a = fc::parse_tool_args(kNeeded);
  auto o = fc::server_options(a, rig, "127.0.0.1");
  EXPECT_EQ(o.cameras, 4);
  EXPECT_EQ(o.sensor_width, 800);
  EXPECT_EQ(o.sensor_height, 600);
  EXPECT_EQ(o.base_address, "127.0.0.1");
  a = fc::parse_tool_args(with({"--cameras", "2", "--sensor", "1024x768", "--packet-loss", "0.1"}));
  o = fc::server_options(a, rig, "127.20.3.1");
  EXPECT_EQ(o.cameras, 2);
  EXPECT_EQ(o.sensor_width, 1024);
  EXPECT_EQ(o.sensor_height, 768);
  EXPECT_DOUBLE_EQ(o.packet_loss, 0.1);
  EXPECT_EQ(o.base_address, "127.20.3.1");
}

TEST(FakeCameraArgs, AliasesAreTheCamerasOtherThan127001) {
  fc::ServerOptions o;
  o.cameras = 3;
  o.base_address = "127.0.0.1";
  EXPECT_EQ(fc::alias_addresses(o), (std::vector<std::string>{"127.0.0.2", "127.0.0.3"}));
  o.base_address = "127.40.2.1";
  EXPECT_EQ(fc::alias_addresses(o),
            (std::vector<std::string>{"127.40.2.1", "127.40.2.2", "127.40.2.3"}));
}

}  // namespace
