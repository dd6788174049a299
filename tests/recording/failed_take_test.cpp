// Takes of runs that fail: a run that fails before anything reaches the recorder (the MQTT broker
// of pipelines/record.yaml not there, the first camera file unreadable) leaves no take; a run
// that fails after frames were recorded keeps them, and the take says it ended on a failure and
// which. Real `mimic run`s; the takes are read back by Python's sqlite3 and by `mimic takes`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mqtt/broker.hpp"
#include "recording/take_test_util.hpp"
#include "support/rendered_frames.hpp"

namespace {

namespace fs = std::filesystem;
using namespace take_test;

constexpr int kFrames = 8;

// The files in a folder of takes (takes, and any journal left beside one).
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename());
  return names;
}

// meta stop_reason, meta failure and the frame, blob row counts of a take, one per line, as
// Python's sqlite3 reads them.
std::string python_read_take(const fs::path& take) {
  const char* script = R"(
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
meta = dict(db.execute('SELECT key, value FROM meta'))
print('stop_reason', meta.get('stop_reason', '(none)'))
print('failure', meta.get('failure', '(none)'))
print('frames', db.execute('SELECT count(*) FROM frames').fetchone()[0])
print('blobs', db.execute('SELECT count(*) FROM blobs').fetchone()[0])
print('last_frame', db.execute('SELECT max(frame) FROM frames').fetchone()[0])
)";
  write_text(take.parent_path() / "read.py", script);
  const auto r =
      mimic_test::run_command(std::string(MIMIC_REFERENCE_PYTHON) + " " +
                              (take.parent_path() / "read.py").string() + " " + take.string());
  fs::remove(take.parent_path() / "read.py");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.output;
}

class FailedTake : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fresh_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Rendered camera files, and a pipeline from them through LED blobs to the recorder, into
  // dir_/takes; the test links the frames it wants into dir_/rec.
  void prepare_files() {
    const auto rendered = mimic_test::render_frames(dir_ / "rendered", kFrames);
    EXPECT_EQ(rendered.exit_code, 0) << rendered.output;
    write_text(dir_ / "p.yaml",
               "version: 1\n" + mimic_test::demonstrator_resources() +
                   "stages:\n"
                   "  source: {plugin: image_files, paths: [rec/cam0/*.png, rec/cam1/*.png], "
                   "rig: rig}\n"
                   "  detect: {plugin: led_blobs, inputs: {frames: source.frames}, rig: rig, "
                   "marker: marker}\n"
                   "  recorder: {plugin: recorder, inputs: {frames: source.frames, blobs: "
                   "detect.blobs}, dir: takes}\n");
  }
  mimic_test::CommandResult run_files() {
    return mimic_test::run_command("cd " + dir_.string() + " && " + MIMIC_CLI +
                                   " run p.yaml --quiet");
  }

  fs::path dir_;
};

TEST_F(FailedTake, RecordWithoutABrokerLeavesNoTake) {
  const int port = mqtt_test::free_port();  // nothing listens there
  const auto r = run_mimic(
      "run " + src("pipelines/record.yaml") +
      " --quiet --set cameras.plugin=synthetic_rig --set live.port=" + std::to_string(port) +
      " --set recorder.dir=" + (dir_ / "takes").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("stage 'live' (mqtt_poses) could not start"), std::string::npos)
      << r.output;
  EXPECT_EQ(files_in(dir_ / "takes"), std::vector<std::string>{}) << r.output;
  const auto listed = run_mimic("takes " + (dir_ / "takes").string());
  EXPECT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_NE(listed.output.find("\n0 takes"), std::string::npos) << listed.output;
}

TEST_F(FailedTake, FirstFrameUnreadableLeavesNoTake) {
  prepare_files();
  mimic_test::link_frames(dir_ / "rendered", dir_ / "rec", 0, kFrames);
  mimic_test::break_frame(dir_ / "rec", 0);
  const auto r = run_files();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("stage 'source' (image_files) failed while producing: "),
            std::string::npos)
      << r.output;
  EXPECT_EQ(files_in(dir_ / "takes"), std::vector<std::string>{}) << r.output;
}

TEST_F(FailedTake, FramesRecordedBeforeAFailureAreKeptAndTheTakeSaysWhy) {
  prepare_files();
  mimic_test::link_frames(dir_ / "rendered", dir_ / "rec", 0, kFrames);
  mimic_test::break_frame(dir_ / "rec", 5);
  const auto r = run_files();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto takes = files_in(dir_ / "takes");
  ASSERT_EQ(takes.size(), 1u) << r.output;
  const fs::path take = dir_ / "takes" / takes[0];
  const auto read = python_read_take(take);
  EXPECT_NE(read.find("stop_reason failure\n"), std::string::npos) << read;
  EXPECT_NE(read.find("failure stage 'source' (image_files) failed while producing after frame "
                      "4: image_files: file "),
            std::string::npos)
      << read;
  EXPECT_NE(read.find("frames 5\nblobs 10\nlast_frame 4\n"), std::string::npos) << read;
  const auto listed = run_mimic("takes " + (dir_ / "takes").string());
  EXPECT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_NE(listed.output.find("failure"), std::string::npos) << listed.output;
  EXPECT_NE(listed.output.find("\n    stage 'source' (image_files) failed while producing after "
                               "frame 4"),
            std::string::npos)
      << listed.output;
  EXPECT_EQ(listed.output.find("writer destroyed"), std::string::npos) << listed.output;

  // A replay of it says that its run failed.
  write_text(dir_ / "replay.yaml",
             "version: 1\n" + mimic_test::demonstrator_resources() +
                 "stages:\n"
                 "  source: {plugin: recording, path: " +
                 take.string() +
                 "}\n"
                 "  match: {plugin: epipolar_matcher, inputs: {blobs: source.blobs}, rig: rig, "
                 "marker: marker}\n"
                 "  pose: {plugin: marker_pose, inputs: {candidates: match.candidates}, rig: rig, "
                 "marker: marker}\n"
                 "  out: {plugin: poses_csv, inputs: {pose: pose.pose}, path: replayed.csv}\n");
  const auto replay = mimic_test::run_command("cd " + dir_.string() + " && " + MIMIC_CLI +
                                              " run replay.yaml --quiet");
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_NE(replay.output.find(": the recording run failed (stage 'source' (image_files) failed"),
            std::string::npos)
      << replay.output;
}

// The control: the same files unbroken make a take that ended with its stream.
TEST_F(FailedTake, UnbrokenFilesEndAtEndOfStream) {
  prepare_files();
  mimic_test::link_frames(dir_ / "rendered", dir_ / "rec", 0, kFrames);
  const auto r = run_files();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto takes = files_in(dir_ / "takes");
  ASSERT_EQ(takes.size(), 1u) << r.output;
  const auto read = python_read_take(dir_ / "takes" / takes[0]);
  EXPECT_NE(read.find("stop_reason end of stream\nfailure (none)\nframes 8\nblobs 16\n"),
            std::string::npos)
      << read;
}

}  // namespace
