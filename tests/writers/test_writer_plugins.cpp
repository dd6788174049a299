// The writer plugins and the program_files sink through their real .so files
// (mimic::testing::StageHarness): declared ports and parameters, the robot resource, emitted
// programs that parse back, files on disk byte for byte, filtered.csv, and clear errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "mimic/harness.hpp"
#include "mimic/packets/robot_program.hpp"
#include "mimic/packets/trajectory.hpp"
#include "mimic/robot_cell.hpp"
#include "support/command.hpp"
#include "writers/readers.hpp"
#include "writers/sample_plan.hpp"
#include "writers/writer_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using mimic::testing::StageHarness;

// A path under the temporary folder that does not exist (program_files must create it).
fs::path temp_dir(const std::string& tag) {
  const fs::path d =
      fs::temp_directory_path() / ("mimic_writer_plugins_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

mimic::RobotProgram run_writer(const std::string& kind, const std::string& params,
                               const mimic::MotionPlan& plan,
                               std::vector<std::string>* warnings = nullptr,
                               const std::string& robot = "{}") {
  StageHarness h(kind, params);
  h.resource("robot", "robot", robot);  // {}: the demonstrator's defaults
  h.push("plan", mimic::Packet::make(plan));
  h.end();
  auto out = h.outputs<mimic::RobotProgram>("program");
  if (warnings) *warnings = h.warnings();
  if (out.size() != 1)
    throw std::runtime_error(kind + " emitted " + std::to_string(out.size()) + " programs");
  return out[0];
}

TEST(WriterPlugins, EveryWriterLoadsAndItsOutputParsesBack) {
  const mimic::MotionPlan plan = mimic::testing::sample_plan();
  size_t moves = 0;
  for (const auto& s : plan.steps) moves += s.kind == mimic::PlanStep::Kind::move;
  auto check = [&](const std::string& kind, auto&& read) {
    SCOPED_TRACE(kind);
    const mimic::RobotProgram prog = run_writer(kind, "{}", plan);
    EXPECT_EQ(prog.language, kind);
    EXPECT_EQ(prog.positions, moves);
    mimic::testing::ReadProgram r;
    ASSERT_NO_THROW(r = read(prog));
    EXPECT_EQ(r.steps.size(), plan.steps.size());
    size_t lines = 0;
    for (const auto& f : prog.files) lines += std::count(f.content.begin(), f.content.end(), '\n');
    std::cout << "  " << kind << ": " << prog.positions << " positions, " << prog.files.size()
              << " files, " << lines << " lines\n";
  };
  check("motoman_inform", [](const auto& p) { return mimic::testing::read_motoman(p); });
  check("abb_rapid", [](const auto& p) { return mimic::testing::read_abb(p); });
  check("kuka_krl", [](const auto& p) { return mimic::testing::read_kuka(p); });
  check("fanuc_ls", [](const auto& p) { return mimic::testing::read_fanuc(p); });
  check("urscript", [](const auto& p) { return mimic::testing::read_urscript(p); });
}

TEST(WriterPlugins, MotomanParametersAndRobotTable) {
  const mimic::MotionPlan plan = mimic::testing::sample_plan(6, 40);
  std::vector<std::string> warnings;
  const auto prog = run_writer(
      "motoman_inform", "{name: spray, max_lines: 200, date: '2026/12/13 11:00'}", plan, &warnings);
  EXPECT_EQ(prog.main_file, "SPRAY.JBI");
  EXPECT_GT(prog.files.size(), 3u);
  const auto r = mimic::testing::read_motoman(prog, {8, 200});
  EXPECT_EQ(r.call_order.front(), "SPRAY_01");
  ASSERT_FALSE(warnings.empty());  // the split is reported
  EXPECT_NE(warnings[0].find("split into"), std::string::npos);
  // the robot resource's PL table wins over the plan's
  {
    StageHarness h("motoman_inform", "{}");
    auto cell = std::make_shared<mimic::RobotCell>(mimic::demonstrator_robot_cell());
    cell->pl_mm = {0, 1, 2};
    h.resource("robot", std::shared_ptr<const void>(cell));
    h.push("plan", mimic::Packet::make(mimic::testing::sample_plan(1, 5)));
    h.end();
    const auto p = h.outputs<mimic::RobotProgram>("program").at(0);
    EXPECT_NE(p.files[0].content.find(" PL=2\r\n"), std::string::npos);
    EXPECT_EQ(p.files[0].content.find(" PL=3"), std::string::npos);
  }
  EXPECT_THROW(StageHarness("motoman_inform", "{name_length: 40}"), std::exception);  // range
  EXPECT_THROW(run_writer("motoman_inform", "{rconf: '1,2'}", plan), std::runtime_error);
}

TEST(WriterPlugins, SpeedOverTheRobotLimitFails) {
  mimic::MotionPlan plan = mimic::testing::sample_plan(1, 4);
  plan.steps[2].move.speed_mm_s = 1200;
  StageHarness h("kuka_krl", "{}");
  h.resource("robot", "robot", "{max_tcp_speed_mm_s: 1000}");
  try {
    h.push("plan", mimic::Packet::make(plan));
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("step 2"), std::string::npos) << e.what();
  }
}

TEST(ProgramFilesSink, WritesEveryFileByteForByteAndTheFilteredTrajectory) {
  const fs::path dir = temp_dir("ok") / "nested" / "out";
  const auto prog = run_writer("motoman_inform", "{max_lines: 150}", mimic::testing::sample_plan());
  StageHarness h("program_files", "{dir: '" + dir.string() + "'}");
  h.push("program", mimic::Packet::make(prog));
  mimic::Trajectory traj;
  traj.pieces.resize(2);
  for (int i = 0; i < 5; ++i) {
    mimic::TrajectorySample s;
    s.frame = i;
    s.t_s = 0.04 * i;
    s.position_mm = {1000.0 + i, -2.5, 100.25};
    s.orientation = Eigen::Quaterniond(0, 1, 0, 0);
    s.speed_mm_s = 25.0 * i;
    traj.pieces[i < 3 ? 0 : 1].push_back(s);
  }
  h.push("trajectory", mimic::Packet::make(traj));
  h.push("raw", mimic::Packet::make(traj));
  h.end();
  EXPECT_EQ(mimic_test::read_file(dir / "raw.csv"), mimic_test::read_file(dir / "filtered.csv"));
  for (const auto& f : prog.files) {
    ASSERT_TRUE(fs::exists(dir / f.name)) << f.name;
    EXPECT_EQ(mimic_test::read_file(dir / f.name), f.content) << f.name;  // CRLF kept
  }
  const std::string csv = mimic_test::read_file(dir / "filtered.csv");
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px,speed_mm_s,source");
  int rows = 0;
  while (std::getline(in, line)) {
    const auto f = mimic::testing::split(line, ',');
    ASSERT_EQ(f.size(), 14u) << line;
    EXPECT_EQ(std::stoi(f[0]), rows);
    EXPECT_NEAR(std::stod(f[1]), 0.04 * rows, 1e-9);
    EXPECT_NEAR(std::stod(f[2]), 1000.0 + rows, 1e-9);
    EXPECT_EQ(f[9], "ok");
    EXPECT_NEAR(std::stod(f[12]), 25.0 * rows, 1e-9);
    ++rows;
  }
  EXPECT_EQ(rows, 5);
  fs::remove_all(temp_dir("ok"));
}

TEST(ProgramFilesSink, ClearErrors) {
  const fs::path base = temp_dir("bad");
  fs::create_directories(base);
  std::ofstream(base / "a_file") << "x";
  const auto prog = run_writer("urscript", "{}", mimic::testing::sample_plan(1, 3));
  {
    // the folder cannot be created: a regular file is in the way, found at validation
    try {
      StageHarness h("program_files", "{dir: '" + (base / "a_file" / "out").string() + "'}");
      FAIL() << "no error";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("a_file' is not a folder"), std::string::npos)
          << e.what();
    }
  }
  {
    // a file name with a path in it is refused when the set is written, and nothing is written
    mimic::RobotProgram evil = prog;
    evil.files[0].name = "../escape.script";
    StageHarness h("program_files", "{dir: '" + (base / "out").string() + "'}");
    h.push("program", mimic::Packet::make(evil));
    EXPECT_THROW(h.end(), std::runtime_error);
    EXPECT_FALSE(fs::exists(base / "escape.script"));
    EXPECT_FALSE(fs::exists(base / "out"));
  }
  {
    // nothing arrived: a warning, no crash
    StageHarness h("program_files", "{dir: '" + (base / "none").string() + "'}");
    h.end();
    ASSERT_EQ(h.warnings().size(), 1u);
    EXPECT_NE(h.warnings()[0].find("no program"), std::string::npos);
  }
  fs::remove_all(base);
}

// An output turned on and never off: a warning, and the program switches it off at its end unless
// the robot resource says outputs_off_at_end: false. Checked in the program as each reader reads
// it.
TEST(WriterPlugins, AnOutputLeftOnIsSwitchedOffAtTheEnd) {
  mimic::MotionPlan plan = mimic::testing::sample_plan(2, 5);
  // without the last pass's spray OFF (and the wait after it)
  while (plan.steps.back().kind != mimic::PlanStep::Kind::set_output) plan.steps.pop_back();
  plan.steps.pop_back();
  auto last_output = [](const mimic::testing::ReadProgram& r) {
    for (auto it = r.steps.rbegin(); it != r.steps.rend(); ++it)
      if (it->kind == mimic::testing::ReadStep::Kind::output) return *it;
    return mimic::testing::ReadStep{};
  };
  for (const auto& w : mimic::testing::every_writer()) {
    const std::string& kind = w.name;
    const auto& read = w.read;
    SCOPED_TRACE(kind);
    std::vector<std::string> warnings;
    const auto r = read(run_writer(kind, "{}", plan, &warnings));
    ASSERT_EQ(r.steps.back().kind, mimic::testing::ReadStep::Kind::output);
    EXPECT_EQ(r.steps.back().output, 1);
    EXPECT_FALSE(r.steps.back().on);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("output 1 (spray) is turned on at t = "), std::string::npos)
        << warnings[0];
    EXPECT_NE(warnings[0].find("switched off at the end"), std::string::npos) << warnings[0];
    const auto kept = read(run_writer(kind, "{}", plan, &warnings, "{outputs_off_at_end: false}"));
    EXPECT_TRUE(last_output(kept).on);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("stays on after the program"), std::string::npos) << warnings[0];
  }
}

}  // namespace
