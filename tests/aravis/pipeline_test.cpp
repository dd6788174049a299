// pipelines/track-cameras.yaml through the mimic command, with Aravis's simulated cameras in place
// of the real ones: the pipeline validates, runs to max_frames and writes one pose row per frame
// set (the simulator shows a ramp, not the marker, so every pose is lost; the rows still come).
// The images are the rig calibration's 1024x768. Tracking the marker over GigE Vision: tests/live.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/sync_sim.hpp"

namespace {

// The command's exit status, its output appended to `output`.
int run(const std::string& cmd, std::string& output) {
  const auto r = mimic_test::run_command(cmd);
  output += r.output;
  return r.exit_code;
}

const std::string kPipeline = std::string(MIMIC_SOURCE_DIR) + "/pipelines/track-cameras.yaml";

TEST(TrackCamerasPipeline, Validates) {
  std::string out;
  EXPECT_EQ(run(std::string(MIMIC_CLI) + " validate " + kPipeline, out), 0) << out;
}

TEST(TrackCamerasPipeline, RunsWithSimulatedCameras) {
  const auto dir = std::filesystem::temp_directory_path() / "mimic-aravis-pipeline";
  std::filesystem::create_directories(dir);
  const auto csv = dir / "poses.csv";
  std::filesystem::remove(csv);
  // The pipeline's synchronisation device (stage `io`).
  mimic_test::SyncSimulator device(dir);
  ASSERT_TRUE(device.up()) << "mimic-sync-sim did not start";
  std::string out;
  const int rc =
      run(std::string(MIMIC_CLI) + " run " + kPipeline +
              " --quiet --set cameras.fake=true --set cameras.trigger=software"
              " --set cameras.sync_tolerance_s=0.019 --set cameras.max_frames=6"
              " --set io.port=" +
              device.link.string() + " --set io.start_delay_s=0 --set io.duration_s=1" +
              " --set sync.path=" + (dir / "io.csv").string() + " --set poses.path=" + csv.string(),
          out);
  ASSERT_EQ(rc, 0) << out;
  std::ifstream in(csv);
  ASSERT_TRUE(in) << "no " << csv;
  std::string line;
  std::vector<long> frames;
  std::getline(in, line);  // header
  while (std::getline(in, line))
    if (!line.empty()) frames.push_back(std::stol(line.substr(0, line.find(','))));
  ASSERT_EQ(frames.size(), 6u) << out;
  for (size_t i = 1; i < frames.size(); ++i) EXPECT_GT(frames[i], frames[i - 1]);
}

}  // namespace
