// The tracking pipelines through the `mimic` command, and mimic-accuracy on their
// output: the track-files command shape is a contract used by acceptance tests.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "mimic/trajectory_io.hpp"
#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kSource = MIMIC_SOURCE_DIR;
const fs::path kAccuracy = fs::path(MIMIC_BINARY_DIR) / "bin" / "mimic-accuracy";

using mimic_test::temp_dir;

int run(const std::string& cmd, std::string* output) {
  const auto r = mimic_test::run_command(cmd);
  *output = r.output;
  return r.exit_code;
}

TEST(PoseCli, TrackFilesContractCommandOnRenderedImages) {
  const fs::path dir = temp_dir("files");
  // Render 12 spray frames to PNG files, with the true poses.
  const fs::path render = dir / "render.yaml";
  std::ofstream(render) << "version: 1\n"
                           "resources:\n"
                           "  rig: {kind: rig_calibration, calibration: "
                        << (kSource / "pipelines/rigs/demonstrator.yaml").string()
                        << "}\n"
                           "  marker: {kind: marker_model, file: "
                        << (kSource / "pipelines/markers/dodecahedron20.yaml").string()
                        << "}\n"
                           "stages:\n"
                           "  source: {plugin: synthetic_rig, scenario: spray, frame_count: 12, "
                           "rig: rig, marker: marker}\n"
                           "  images: {plugin: image_writer, inputs: {frames: source.frames}, dir: "
                        << (dir / "rec").string()
                        << "}\n"
                           "  truth: {plugin: poses_csv, inputs: {pose: source.truth}, path: "
                        << (dir / "truth.csv").string() << "}\n";
  std::string out;
  ASSERT_EQ(run(std::string(MIMIC_CLI) + " run " + render.string(), &out), 0) << out;

  const fs::path poses = dir / "poses.csv";
  const std::string cmd =
      std::string(MIMIC_CLI) + " run " + (kSource / "pipelines/track-files.yaml").string() +
      " --set source.paths=" + (dir / "rec/cam0/*.png").string() + "," +
      (dir / "rec/cam1/*.png").string() +
      " --set rig.calibration=" + (kSource / "pipelines/rigs/demonstrator.yaml").string() +
      " --set out.path=" + poses.string();
  ASSERT_EQ(run(cmd, &out), 0) << cmd << "\n" << out;
  const auto truth = mimic::read_pose_csv(dir / "truth.csv");
  const auto got = mimic::read_pose_csv(poses);
  ASSERT_EQ(got.size(), 12u);
  ASSERT_EQ(truth.size(), 12u);
  int ok = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].frame, truth[i].frame);
    if (got[i].status != mimic::PoseStatus::ok) continue;
    ++ok;
    EXPECT_LT((got[i].position_mm - truth[i].position_mm).norm(), 5.0) << "frame " << i;
    EXPECT_LT(2 * std::acos(std::min(1.0, std::abs(got[i].orientation.dot(truth[i].orientation)))) *
                  57.2958,
              3.0);
  }
  EXPECT_GE(ok, 11);

  ASSERT_EQ(
      run(kAccuracy.string() + " " + (dir / "truth.csv").string() + " " + poses.string(), &out), 0)
      << out;
  EXPECT_NE(out.find("Table 5.5"), std::string::npos) << out;
  EXPECT_NE(out.find("Mean Absolute Error"), std::string::npos) << out;
  EXPECT_NE(out.find("gross errors"), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST(PoseCli, TrackSyntheticWritesPosesThesisPosesAndTruth) {
  const fs::path dir = temp_dir("synthetic");
  std::string out;
  const std::string cmd =
      std::string(MIMIC_CLI) + " run " + (kSource / "pipelines/track-synthetic.yaml").string() +
      " --set source.frame_count=10 --set out.path=" + (dir / "p.csv").string() +
      " --set out_thesis.path=" + (dir / "pt.csv").string() +
      " --set truth.path=" + (dir / "t.csv").string();
  ASSERT_EQ(run(cmd, &out), 0) << out;
  for (const char* f : {"p.csv", "pt.csv", "t.csv"})
    EXPECT_EQ(mimic::read_pose_csv(dir / f).size(), 10u) << f;
  fs::remove_all(dir);
}

TEST(PoseCli, AccuracyToolRejectsBadFiles) {
  const fs::path dir = temp_dir("acc");
  std::ofstream(dir / "bad.csv")
      << "frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px\n1,0.0,abc,0,0,1,0,0,0,ok,4,0.1\n";
  std::string out;
  EXPECT_EQ(
      run(kAccuracy.string() + " " + (dir / "bad.csv").string() + " " + (dir / "bad.csv").string(),
          &out),
      1);
  EXPECT_NE(out.find("bad.csv:2"), std::string::npos) << out;
  EXPECT_EQ(run(kAccuracy.string() + " " + (dir / "missing.csv").string() + " x", &out), 1);
  EXPECT_NE(out.find("missing.csv"), std::string::npos) << out;
  fs::remove_all(dir);
}

}  // namespace
