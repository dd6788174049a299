// Tool-tip (pivot) calibration through the `mimic` command, against ground truth generated
// independently (make_pivot_poses.py: scipy rotations, a known tip and divot, tracking noise), and
// the fit itself on exact poses built here with Eigen; bad input is an error that says what, and
// never leaves a TOOL.yaml behind. The robot resource's tool_file is checked against its `tool`
// list: the same tip given either way must give the same program.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "mimic/pivot_calibration/pivot_fit.hpp"
#include "mimic/tool_calibration.hpp"
#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;

// Every .mod file of a folder, in name order, with its name.
std::string dir_text(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".mod") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::string s;
  for (const auto& f : files) s += f.filename().string() + "\n" + mimic_test::read_file(f);
  return s;
}

fs::path scratch() {
  static const fs::path d =
      fs::temp_directory_path() / ("mimic_tool_calibration_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

struct Truth {
  Eigen::Vector3d tip_mm, pivot_mm;
};

// Writes name.csv with the reference generator and returns its truth.
Truth generate(const std::string& name, const std::string& args) {
  const fs::path csv = scratch() / (name + ".csv"), truth = scratch() / (name + ".truth");
  const std::string cmd = std::string(MIMIC_REFERENCE_PYTHON) + " " + MIMIC_SOURCE_DIR +
                          "/tests/tool_calibration/make_pivot_poses.py " + csv.string() + " " +
                          truth.string() + " " + args;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  Truth t;
  std::ifstream in(truth);
  std::string key;
  in >> key >> t.tip_mm.x() >> t.tip_mm.y() >> t.tip_mm.z();
  EXPECT_EQ(key, "tip");
  in >> key >> t.pivot_mm.x() >> t.pivot_mm.y() >> t.pivot_mm.z();
  EXPECT_EQ(key, "pivot");
  return t;
}

struct CommandRun {
  int rc = -1;
  std::string log;
  fs::path out;
};

CommandRun calibrate(const std::string& name, const std::vector<std::string>& extra = {}) {
  CommandRun r;
  r.out = scratch() / (name + "_TOOL.yaml");
  std::string cmd =
      std::string(MIMIC_CLI) + " run " + MIMIC_SOURCE_DIR +
      "/pipelines/calibrate-tool.yaml --set source.path=" + (scratch() / (name + ".csv")).string() +
      " --set out.path=" + r.out.string();
  for (const auto& e : extra) cmd += " --set " + e;
  const fs::path log = scratch() / (name + ".log");
  cmd += " > " + log.string() + " 2>&1";
  r.rc = std::system(cmd.c_str());
  r.log = cmd + "\n" + mimic_test::read_file(log);
  return r;
}

// TOOL.yaml read with the standard library only: "key: [a, b, c]" and "key: v" lines.
struct ToolFile {
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Constant(NAN), pivot_mm = tip_mm;
  double rms_mm = NAN;
  int poses_used = -1, poses_rejected = -1;
};
ToolFile read_tool(const fs::path& file) {
  ToolFile t;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    double a, b, c;
    if (std::sscanf(line.c_str(), "tip_mm: [%lf, %lf, %lf]", &a, &b, &c) == 3) t.tip_mm = {a, b, c};
    if (std::sscanf(line.c_str(), "pivot_mm: [%lf, %lf, %lf]", &a, &b, &c) == 3)
      t.pivot_mm = {a, b, c};
    std::sscanf(line.c_str(), "rms_mm: %lf", &t.rms_mm);
    std::sscanf(line.c_str(), "poses_used: %d", &t.poses_used);
    std::sscanf(line.c_str(), "poses_rejected: %d", &t.poses_rejected);
  }
  return t;
}

// The figure: known tip, 0.1 mm tracking noise with the matching orientation noise (0.1 mm at
// the marker's 50 mm radius), up to 30 deg of tilt; tip error <= 0.3 mm. Several recordings,
// tips and divots, none of them the one the defaults were chosen on.
TEST(ToolCalibration, SyntheticPivotsGiveTheTipWithin0_3mm) {
  struct Case {
    std::string name, args;
  };
  const std::vector<Case> cases = {
      {"pivot_a", "--seed 11"},
      {"pivot_b", "--seed 12 --poses 120 --tip=25,40,-210 --pivot=900,-300,40"},
      {"pivot_c", "--seed 13 --poses 600 --tip=-3,2,-95 --pivot=1600,420,350 --tilt-deg 20"},
      {"pivot_d", "--seed 14 --tip=60,-15,-140 --pivot=1000,0,0"},
      // tilting only, never turning the tool about its own axis
      {"pivot_e", "--seed 15 --no-spin --poses 200"},
  };
  double worst = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const Truth truth = generate(c.name, c.args);
    const CommandRun run = calibrate(c.name);
    ASSERT_EQ(run.rc, 0) << run.log;
    const ToolFile t = read_tool(run.out);
    const double tip_err = (t.tip_mm - truth.tip_mm).norm();
    const double pivot_err = (t.pivot_mm - truth.pivot_mm).norm();
    EXPECT_LE(tip_err, 0.3);
    EXPECT_LE(pivot_err, 0.3);
    EXPECT_GT(t.poses_used, 50);
    EXPECT_GT(t.rms_mm, 0.0);
    EXPECT_LT(t.rms_mm, 1.0);
    worst = std::max(worst, tip_err);
    std::printf("  %s: tip error %.3f mm, divot error %.3f mm, rms %.3f mm, %d poses used\n",
                c.name.c_str(), tip_err, pivot_err, t.rms_mm, t.poses_used);
  }
  std::printf("  worst tip error %.3f mm (limit 0.3 mm)\n", worst);
}

// 8 % of the poses with the tip slipped 5-20 mm out of the divot: rejected, the tip still found.
TEST(ToolCalibration, SlippedPosesAreRejected) {
  const Truth truth = generate("slipped", "--mode outliers --seed 21 --poses 400");
  const CommandRun run = calibrate("slipped");
  ASSERT_EQ(run.rc, 0) << run.log;
  const ToolFile t = read_tool(run.out);
  EXPECT_LE((t.tip_mm - truth.tip_mm).norm(), 0.3);
  EXPECT_GT(t.poses_rejected, 10);
  EXPECT_NE(run.log.find("outlier poses rejected"), std::string::npos) << run.log;
  std::printf("  slipped: tip error %.3f mm, %d poses rejected\n", (t.tip_mm - truth.tip_mm).norm(),
              t.poses_rejected);
}

// The fit on exact poses built here (no noise): the tip and divot come back to rounding.
TEST(PivotFit, ExactPosesGiveTheExactTip) {
  namespace pc = mimic::pivot_calibration;
  const Eigen::Vector3d tip(-4.0, 17.0, -120.0), pivot(1234.0, -56.0, 78.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<pc::PivotPose> poses;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng)).normalized();
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.5 * u(rng), axis));
    poses.push_back({i, q, pivot - (q * tip)});
  }
  const pc::PivotFit f = pc::fit_pivot(poses, {});
  EXPECT_LT((f.tip_mm - tip).norm(), 1e-6);
  EXPECT_LT((f.pivot_mm - pivot).norm(), 1e-6);
  EXPECT_TRUE(f.rejected_frames.empty());
  EXPECT_EQ(f.poses_used, 40u);
}

// TOOL.yaml: what is written reads back (to its 4 decimals), and a broken file names its line.
TEST(ToolFile, WrittenFileReadsBackAndBrokenFilesNameTheLine) {
  mimic::ToolCalibration t;
  t.tip_mm = {1.23456, -0.5, 170.0};
  t.pivot_mm = {1000, 2000.25, -3};
  t.rms_mm = 0.12345;
  t.poses_used = 77;
  t.poses_rejected = 3;
  const mimic::ToolCalibration r = mimic::parse_tool_yaml(mimic::format_tool_yaml(t), "T.yaml");
  EXPECT_LT((r.tip_mm - t.tip_mm).norm(), 1e-4);
  EXPECT_LT((r.pivot_mm - t.pivot_mm).norm(), 1e-4);
  EXPECT_NEAR(r.rms_mm, t.rms_mm, 1e-4);
  EXPECT_EQ(r.poses_used, 77);
  EXPECT_EQ(r.poses_rejected, 3);
  auto message = [](const std::string& text) {
    try {
      mimic::parse_tool_yaml(text, "T.yaml");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("tip_mm: [1, 2, 3\n").find("T.yaml:"), std::string::npos);
  EXPECT_NE(message("# c\ntip_mm: [1, .nan, 3]\n").find("T.yaml:2: 'tip_mm' element 1"),
            std::string::npos);
  EXPECT_NE(message("rms_mm: 1\n").find("no 'tip_mm'"), std::string::npos);
  EXPECT_NE(message("- 1\n").find("not a tool calibration"), std::string::npos);
}

void expect_failure(const CommandRun& run, const std::string& says) {
  EXPECT_NE(run.rc, 0) << run.log;
  EXPECT_NE(run.log.find(says), std::string::npos) << "expected '" << says << "' in\n" << run.log;
}

TEST(ToolCalibration, DegenerateRotationIsAnErrorAndKeepsTheOldFile) {
  generate("one_axis", "--mode one_axis --seed 31");
  generate("small", "--mode small --seed 32");
  for (const std::string name : {"one_axis", "small"}) {
    SCOPED_TRACE(name);
    // a good TOOL.yaml from before must survive a failed calibration untouched
    const fs::path out = scratch() / (name + "_TOOL.yaml");
    { std::ofstream(out) << "tip_mm: [1, 2, 3]\n"; }
    const CommandRun run = calibrate(name);
    expect_failure(run, "pivot calibration is degenerate");
    expect_failure(run, name == "one_axis" ? "turn about one axis only" : "turn too little");
    EXPECT_EQ(mimic_test::read_file(out), "tip_mm: [1, 2, 3]\n");
    EXPECT_FALSE(fs::exists(out.string() + ".part"));
  }
}

TEST(ToolCalibration, TooFewPosesLostRowsAndNonFiniteRowsAreErrors) {
  generate("few", "--seed 41 --poses 15");
  CommandRun run = calibrate("few");
  expect_failure(run, "needs at least 20 tracked poses");
  EXPECT_FALSE(fs::exists(run.out));
  // the minimum is a parameter: with 10 the same recording calibrates
  run = calibrate("few", {"out.min_poses=10"});
  EXPECT_EQ(run.rc, 0) << run.log;

  generate("lost", "--mode lost --seed 42 --poses 50");
  run = calibrate("lost");
  expect_failure(run, "no tracked pose (status ok) among 50 rows");
  EXPECT_FALSE(fs::exists(run.out));

  generate("nonfinite", "--mode nonfinite --seed 43 --poses 100");
  run = calibrate("nonfinite");
  // the row after the header line holding frame 50 is line 52
  expect_failure(run, "nonfinite.csv:52: column 'x'");
  EXPECT_FALSE(fs::exists(run.out));

  fs::remove(scratch() / "missing.csv");
  run = calibrate("missing");
  expect_failure(run, "missing.csv");
  EXPECT_FALSE(fs::exists(run.out));
}

// The robot resource: tool_file gives the same TCP as the tool list with the file's tip and the
// identity rotation, so the program written from one demonstration is byte-identical.
TEST(ToolCalibration, RobotToolFileIsTheToolListsTranslation) {
  const fs::path tool = scratch() / "robot_TOOL.yaml";
  {
    std::ofstream(tool) << "tip_mm: [12.5, -7.25, -150.0]\npivot_mm: [0, 0, 0]\nrms_mm: 0.1\n"
                           "poses_used: 100\n";
  }
  auto program = [&](const std::string& name, const std::string& tool_set) {
    CommandRun r;
    r.out = scratch() / ("prog_" + name);
    fs::remove_all(r.out);
    std::string cmd = std::string(MIMIC_CLI) + " run " + MIMIC_SOURCE_DIR +
                      "/pipelines/program-from-trajectory.yaml --set writer.plugin=abb_rapid" +
                      " --set out.dir=" + r.out.string() + " " + tool_set;
    cmd += " > " + (scratch() / (name + ".log")).string() + " 2>&1";
    r.rc = std::system(cmd.c_str());
    r.log = cmd + "\n" + mimic_test::read_file(scratch() / (name + ".log"));
    return r;
  };
  const CommandRun listed = program("listed", "--set 'robot.tool=[12.5,-7.25,-150,1,0,0,0]'");
  const CommandRun filed = program("filed", "--set robot.tool_file=" + tool.string());
  const CommandRun none = program("none", "");
  ASSERT_EQ(listed.rc, 0) << listed.log;
  ASSERT_EQ(filed.rc, 0) << filed.log;
  ASSERT_EQ(none.rc, 0) << none.log;
  const std::string a = dir_text(listed.out), b = dir_text(filed.out), c = dir_text(none.out);
  ASSERT_FALSE(a.empty()) << listed.log;
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c) << "the tool did not change the program";

  const CommandRun both =
      program("both", "--set 'robot.tool=[0,0,0,1,0,0,0]' --set robot.tool_file=" + tool.string());
  expect_failure(both, "give either 'tool' or 'tool_file', not both");

  const fs::path bad = scratch() / "bad_TOOL.yaml";
  { std::ofstream(bad) << "pivot_mm: [1, 2, 3]\n"; }
  expect_failure(program("bad", "--set robot.tool_file=" + bad.string()), "no 'tip_mm'");
  { std::ofstream(bad) << "tip_mm: [1, 2]\n"; }
  expect_failure(program("bad2", "--set robot.tool_file=" + bad.string()),
                 "bad_TOOL.yaml:1: 'tip_mm' must be a list of 3 numbers");
}

}  // namespace
