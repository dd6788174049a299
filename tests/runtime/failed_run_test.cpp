// A run that fails leaves no program made from a part of the demonstration: the program sink
// (program_files) is not finished when a stage upstream of it failed or a failure stopped its
// source early, the error names it as --strict does, and the folder keeps the set a previous run
// wrote, byte for byte. The other sinks keep what arrived (poses.csv), and a failure that leaves
// the program whole (a sink failing at its own end) does not undo the written set. Every run is a
// real `mimic run` over rendered camera images; the failure is the product's own, a frame file
// that cannot be decoded.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "support/command.hpp"
#include "support/rendered_frames.hpp"

namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 50;

// Images -> tracking -> KUKA program set in out/, and every pose into poses.csv; `extra`: more
// stages.
std::string image_pipeline(const std::string& extra = {}) {
  return "version: 1\n" + mimic_test::demonstrator_resources() +
         "  robot: {kind: robot}\n"
         "stages:\n"
         "  source: {plugin: image_files, paths: [rec/cam0/*.png, rec/cam1/*.png], rig: rig}\n"
         "  detect: {plugin: led_blobs, inputs: {frames: source.frames}, rig: rig, marker: "
         "marker}\n"
         "  match: {plugin: epipolar_matcher, inputs: {blobs: detect.blobs}, rig: rig, marker: "
         "marker}\n"
         "  pose: {plugin: marker_pose, inputs: {candidates: match.candidates}, rig: rig, "
         "marker: marker}\n"
         "  collect: {plugin: trajectory_accumulator, inputs: {poses: pose.pose}}\n"
         "  fill: {plugin: gap_filler, inputs: {trajectory: collect.trajectory}}\n"
         "  segment: {plugin: segmenter, inputs: {trajectory: fill.trajectory}}\n"
         "  writer: {plugin: kuka_krl, inputs: {plan: segment.plan}}\n"
         "  out: {plugin: program_files, inputs: {program: writer.program, trajectory: "
         "fill.trajectory}, dir: out, report: false}\n"
         "  poses: {plugin: poses_csv, inputs: {pose: pose.pose}, path: poses.csv}\n" +
         extra;
}

// Every file of a folder (the manifest included) and its bytes.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) m[e.path().filename().string()] = mimic_test::read_file(e.path());
  return m;
}

// Rows of a CSV with a header line.
size_t data_rows(const std::string& csv) {
  size_t lines = 0;
  std::istringstream in(csv);
  for (std::string l; std::getline(in, l);) lines += l.empty() ? 0 : 1;
  return lines ? lines - 1 : 0;
}

class FailedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    rendered_ = new fs::path(mimic_test::temp_dir("failed-run-frames"));
    render_ = new mimic_test::CommandResult(mimic_test::render_frames(*rendered_, kFrames));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*rendered_);
    delete rendered_;
    delete render_;
  }
  void SetUp() override {
    ASSERT_EQ(render_->exit_code, 0) << render_->output;
    dir_ = mimic_test::temp_dir(std::string("failed-run-") +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  mimic_test::CommandResult run(const std::string& pipeline, const std::string& flags = {}) {
    std::ofstream(dir_ / "p.yaml") << pipeline;
    return mimic_test::run_command("cd " + dir_.string() + " && " + MIMIC_CLI +
                                   " run p.yaml --quiet " + flags);
  }
  // A first good run over frames [0, count): the set every later run is compared with.
  std::map<std::string, std::string> good_set(int count) {
    mimic_test::link_frames(*rendered_, dir_ / "rec", 0, count);
    const auto good = run(image_pipeline());
    EXPECT_EQ(good.exit_code, 0) << good.output;
    const auto set = contents(dir_ / "out");
    EXPECT_TRUE(set.count("MIMIC.src")) << good.output;
    EXPECT_EQ(data_rows(set.at("filtered.csv")), size_t(count)) << good.output;
    return set;
  }

  static fs::path* rendered_;
  static mimic_test::CommandResult* render_;
  fs::path dir_;
};
fs::path* FailedRun::rendered_ = nullptr;
mimic_test::CommandResult* FailedRun::render_ = nullptr;

const char* kWithheld =
    "nothing written by stage 'out' (program_files) (its folder keeps the previous outputs)";

TEST_F(FailedRun, AFrameThatCannotBeReadKeepsThePreviousProgramSet) {
  const auto before = good_set(kFrames);

  // Frame 30 of camera 0 cut short: the source fails after frame 29, the chain behind it has the
  // first 30 frames, which would make a program of the first 1.2 s of the path.
  mimic_test::break_frame(dir_ / "rec", 30);
  const auto failed = run(image_pipeline());
  EXPECT_EQ(failed.exit_code, 1) << failed.output;
  EXPECT_NE(failed.output.find("stage 'source' (image_files) failed while producing after frame "
                               "29: image_files: file "),
            std::string::npos)
      << failed.output;
  EXPECT_NE(failed.output.find(kWithheld), std::string::npos) << failed.output;
  EXPECT_NE(failed.output.find("  out: nothing written (the run failed"), std::string::npos)
      << failed.output;
  EXPECT_EQ(contents(dir_ / "out"), before) << "the previous set must stay, byte for byte";
  // The poses that were tracked are the record of what happened: that sink wrote them.
  EXPECT_EQ(data_rows(mimic_test::read_file(dir_ / "poses.csv")), 30u) << failed.output;

  // The same pipeline over the 30 good frames alone does not fail, and replaces the set.
  for (const char* cam : {"cam0", "cam1"})
    for (int f = 30; f < kFrames; ++f) fs::remove(dir_ / "rec" / cam / mimic_test::frame_file(f));
  const auto shorter = run(image_pipeline());
  EXPECT_EQ(shorter.exit_code, 0) << shorter.output;
  const auto replaced = contents(dir_ / "out");
  EXPECT_EQ(data_rows(replaced.at("filtered.csv")), 30u);
  EXPECT_NE(replaced.at("MIMIC.dat"), before.at("MIMIC.dat"));
}

// A failure in a branch the program does not depend on (a sink chain beside it, fed by the same
// poses) still stops the image source, whose images then stop reaching the program: the program
// would be made of the first 20-odd frames.
TEST_F(FailedRun, AFailureInAnotherBranchStopsTheSourceAndKeepsTheSet) {
  const auto before = good_set(kFrames);
  const auto failed = run(image_pipeline("  thrower: {plugin: test_thrower, throw_at: 20, inputs: "
                                         "{poses: pose.pose}}\n"
                                         "  thrown: {plugin: test_sink, path: thrown.txt, inputs: "
                                         "{poses: thrower.poses}}\n"),
                          std::string("--plugin-path ") + MIMIC_TEST_PLUGIN_DIR);
  EXPECT_EQ(failed.exit_code, 1) << failed.output;
  EXPECT_NE(failed.output.find("stage 'thrower' (test_thrower) failed on frame 20"),
            std::string::npos)
      << failed.output;
  EXPECT_NE(failed.output.find(kWithheld), std::string::npos) << failed.output;
  EXPECT_EQ(contents(dir_ / "out"), before);
  // Poses enough for a program reached the chain, and the source stopped before its end.
  const size_t tracked = data_rows(mimic_test::read_file(dir_ / "poses.csv"));
  EXPECT_GE(tracked, 20u) << failed.output;
  EXPECT_LT(tracked, size_t(kFrames)) << "the failure stopped the image source early";
}

// A sink failing at its own end of stream comes after every source ended: the program is whole,
// and the set it makes replaces the previous one whichever sink finishes first.
TEST_F(FailedRun, ASinkFailingAtItsEndLeavesTheWholeProgramWritten) {
  const auto before = good_set(40);
  mimic_test::link_frames(*rendered_, dir_ / "rec", 40, kFrames - 40);
  const auto failed = run(image_pipeline("  late: {plugin: test_sink, path: no-folder/late.txt, "
                                         "inputs: {poses: pose.pose}}\n"),
                          std::string("--plugin-path ") + MIMIC_TEST_PLUGIN_DIR);
  EXPECT_EQ(failed.exit_code, 1) << failed.output;
  EXPECT_NE(failed.output.find("stage 'late' (test_sink) failed at end of stream: cannot write"),
            std::string::npos)
      << failed.output;
  EXPECT_EQ(failed.output.find("nothing written"), std::string::npos) << failed.output;
  const auto written = contents(dir_ / "out");
  EXPECT_EQ(data_rows(written.at("filtered.csv")), size_t(kFrames)) << failed.output;
  EXPECT_NE(written.at("MIMIC.dat"), before.at("MIMIC.dat"));
}

}  // namespace
