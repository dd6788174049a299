// The calibration grid program through the `mimic` command, in every robot language: the program
// read back from disk with the independent readers (tests/writers/readers.hpp) visits exactly the
// nodes of grid.csv in order, stops at each (no blending), dwells, pulses the LED output and stays
// inside the robot's envelope; grid.csv holds the workspace lattice at the spacing asked for.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>
#include <sstream>

#include "mimic/calibration_grid.hpp"
#include "writers/program_dir.hpp"
#include "writers/readers.hpp"

namespace {

namespace fs = std::filesystem;
using mimic::testing::ReadProgram;
using mimic::testing::ReadStep;
using mimic::testing::slurp;

const std::string kPipeline =
    std::string(MIMIC_SOURCE_DIR) + "/pipelines/calibration-grid-program.yaml";

// The demonstrator robot of the pipeline (thesis §5.1), written out here independently of the
// robot resource's defaults: workspace box and the 50 mm envelope margin.
const Eigen::Vector3d kWorkMin(700, -500, 0), kWorkMax(1700, 500, 400);
constexpr double kMarginMm = 50.0;

struct Language {
  std::string kind;
  std::vector<std::string> exts;
  std::string main_ext;
  std::function<ReadProgram(const mimic::RobotProgram&)> read;
  double position_tol_mm;  // the format's resolution
  double speed_tol_mm_s;
};

const std::vector<Language>& languages() {
  static const std::vector<Language> l = {
      {"motoman_inform",
       {".JBI"},
       ".JBI",
       [](const auto& p) { return mimic::testing::read_motoman(p); },
       5e-4,
       0.05},
      {"abb_rapid",
       {".mod"},
       ".mod",
       [](const auto& p) { return mimic::testing::read_abb(p); },
       5e-4,
       0.05},
      {"kuka_krl",
       {".src", ".dat"},
       ".src",
       [](const auto& p) { return mimic::testing::read_kuka(p); },
       5e-4,
       0.005},
      {"fanuc_ls",
       {".ls"},
       ".ls",
       [](const auto& p) { return mimic::testing::read_fanuc(p); },
       5e-4,
       0.5},
      {"urscript",
       {".script"},
       ".script",
       [](const auto& p) { return mimic::testing::read_urscript(p); },
       5e-4,
       0.005},
  };
  return l;
}

struct CommandRun {
  int rc = -1;
  std::string log;
  fs::path dir;
};

CommandRun run_mimic(const std::string& name, const std::vector<std::string>& sets) {
  CommandRun r;
  const fs::path base =
      fs::temp_directory_path() / ("mimic_grid_program_" + std::to_string(getpid()));
  fs::create_directories(base);
  r.dir = base / name;
  fs::remove_all(r.dir);
  std::string cmd =
      std::string(MIMIC_CLI) + " run " + kPipeline + " --set out.dir=" + r.dir.string();
  for (const auto& s : sets) cmd += " --set '" + s + "'";
  const fs::path log = base / (name + ".log");
  cmd += " > " + log.string() + " 2>&1";
  r.rc = std::system(cmd.c_str());
  r.log = cmd + "\n" + slurp(log);
  return r;
}

// grid.csv read with nothing but the standard library: frame,x,y,z per line.
std::vector<std::array<double, 4>> read_grid(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame,x,y,z");
  std::vector<std::array<double, 4>> rows;
  while (std::getline(in, line)) {
    std::array<double, 4> r{};
    char c1, c2, c3;
    std::istringstream s(line);
    s >> r[0] >> c1 >> r[1] >> c2 >> r[2] >> c3 >> r[3];
    EXPECT_TRUE(s && c1 == ',' && c2 == ',' && c3 == ',') << line;
    rows.push_back(r);
  }
  return rows;
}

// The lattice of the box at `spacing`, as a set of rounded positions.
std::set<std::array<long, 3>> lattice(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                      double spacing) {
  std::set<std::array<long, 3>> s;
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += spacing)
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += spacing)
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += spacing)
        s.insert({std::lround(x * 1000), std::lround(y * 1000), std::lround(z * 1000)});
  return s;
}

// Quaternions (w x y z) of the moves' orientations, converted by scipy (tests/writers).
std::vector<Eigen::Vector4d> to_quaternions(const std::vector<ReadStep>& moves,
                                            const fs::path& scratch) {
  {
    std::ofstream f(scratch / "rot.txt");
    for (const auto& m : moves) {
      f << m.rot_kind;
      for (double v : m.rot) f << ' ' << v;
      f << '\n';
    }
  }
  const std::string cmd = std::string(MIMIC_REFERENCE_PYTHON) + " " + MIMIC_SOURCE_DIR +
                          "/tests/writers/to_quaternion.py " + (scratch / "rot.txt").string() +
                          " > " + (scratch / "quat.txt").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(scratch / "quat.txt");
  std::vector<Eigen::Vector4d> q;
  Eigen::Vector4d v;
  while (in >> v[0] >> v[1] >> v[2] >> v[3]) q.push_back(v);
  return q;
}

struct Expect {
  Eigen::Vector3d lo = kWorkMin, hi = kWorkMax;
  double spacing_mm = 100, speed_mm_s = 250, dwell_s = 0.5, pulse_s = 0.2;
  int led = 1;
  size_t nodes = 605;
  Eigen::Vector4d q_wxyz{0, 1, 0, 0};
};

void check_program(const Language& lang, const CommandRun& run, const Expect& e) {
  ASSERT_EQ(run.rc, 0) << run.log;
  // grid.csv: the lattice of the box, frames 0..n-1 in visiting order, neighbours one spacing apart
  const auto grid = read_grid(run.dir / "grid.csv");
  ASSERT_EQ(grid.size(), e.nodes);
  std::set<std::array<long, 3>> seen;
  for (size_t i = 0; i < grid.size(); ++i) {
    EXPECT_EQ(grid[i][0], double(i));
    seen.insert({std::lround(grid[i][1] * 1000), std::lround(grid[i][2] * 1000),
                 std::lround(grid[i][3] * 1000)});
    if (i > 0) {
      const Eigen::Vector3d d(grid[i][1] - grid[i - 1][1], grid[i][2] - grid[i - 1][2],
                              grid[i][3] - grid[i - 1][3]);
      EXPECT_NEAR(d.norm(), e.spacing_mm, 1e-6) << "node " << i;
    }
  }
  EXPECT_EQ(seen, lattice(e.lo, e.hi, e.spacing_mm));
  // ... and it is the core's node list, node for node (the format the calibration reads)
  const auto core = mimic::grid_nodes(e.lo, e.hi, e.spacing_mm);
  ASSERT_EQ(core.size(), grid.size());
  for (size_t i = 0; i < grid.size(); ++i)
    EXPECT_LT((core[i].position_mm - Eigen::Vector3d(grid[i][1], grid[i][2], grid[i][3])).norm(),
              1e-6);

  // the program, read back from disk
  const auto prog = mimic::testing::read_program_dir(run.dir, lang.kind, lang.exts, lang.main_ext);
  ASSERT_FALSE(prog.main_file.empty());
  ReadProgram r;
  ASSERT_NO_THROW(r = lang.read(prog)) << "main " << prog.main_file;
  // per node: move (fine) [wait dwell] LED on, wait pulse, LED off
  const size_t per_node = e.dwell_s > 0 ? 5 : 4;
  ASSERT_EQ(r.steps.size(), per_node * e.nodes);
  std::vector<ReadStep> moves;
  for (size_t i = 0; i < e.nodes; ++i) {
    SCOPED_TRACE("node " + std::to_string(i));
    const ReadStep* s = &r.steps[i * per_node];
    ASSERT_EQ(s[0].kind, ReadStep::Kind::move);
    moves.push_back(s[0]);
    const Eigen::Vector3d node(grid[i][1], grid[i][2], grid[i][3]);
    EXPECT_LT((s[0].position_mm - node).norm(), lang.position_tol_mm);
    EXPECT_TRUE(s[0].blend_mm == 0 || (s[0].blend_mm < 0 && s[0].level == 0))
        << "blend " << s[0].blend_mm << " level " << s[0].level << ": not a stop point";
    EXPECT_NEAR(s[0].speed_mm_s, e.speed_mm_s, lang.speed_tol_mm_s);
    const Eigen::Vector3d p = s[0].position_mm;
    EXPECT_TRUE((p.array() >= kWorkMin.array() - kMarginMm).all() &&
                (p.array() <= kWorkMax.array() + kMarginMm).all())
        << "outside the envelope: " << p.transpose();
    size_t k = 1;
    if (e.dwell_s > 0) {
      ASSERT_EQ(s[k].kind, ReadStep::Kind::wait);
      EXPECT_NEAR(s[k].wait_s, e.dwell_s, 1e-6);
      ++k;
    }
    ASSERT_EQ(s[k].kind, ReadStep::Kind::output);
    EXPECT_EQ(s[k].output, e.led);
    EXPECT_TRUE(s[k].on);
    ASSERT_EQ(s[k + 1].kind, ReadStep::Kind::wait);
    EXPECT_NEAR(s[k + 1].wait_s, e.pulse_s, 1e-6);
    ASSERT_EQ(s[k + 2].kind, ReadStep::Kind::output);
    EXPECT_EQ(s[k + 2].output, e.led);
    EXPECT_FALSE(s[k + 2].on);
  }
  const auto q = to_quaternions(moves, run.dir);
  ASSERT_EQ(q.size(), moves.size());
  for (size_t i = 0; i < q.size(); ++i)
    EXPECT_NEAR(std::abs(q[i].dot(e.q_wxyz)), 1.0, 1e-6) << "node " << i << " " << q[i].transpose();
}

TEST(GridProgram, EveryLanguageVisitsTheGridNodesInOrderStopsAndPulses) {
  for (const auto& lang : languages()) {
    SCOPED_TRACE(lang.kind);
    const CommandRun run = run_mimic(lang.kind, {"writer.plugin=" + lang.kind});
    check_program(lang, run, Expect{});
    std::cout << "  " << lang.kind << ": 605 nodes visited, stopped at and pulsed in order\n";
  }
}

TEST(GridProgram, ParametersReachTheProgram) {
  Expect e;
  e.spacing_mm = 250;  // 5 x 5 x 2 nodes over 1000 x 1000 x 400 mm
  e.nodes = 50;
  e.speed_mm_s = 500;
  e.dwell_s = 0;
  e.pulse_s = 0.35;
  e.led = 3;
  e.q_wxyz = Eigen::Vector4d(1, 0, 0, 0);
  for (const auto& lang : languages()) {
    SCOPED_TRACE(lang.kind);
    const CommandRun run = run_mimic(lang.kind + "_params",
                                     {"writer.plugin=" + lang.kind, "grid.spacing_mm=250",
                                      "grid.speed_mm_s=500", "grid.dwell_s=0", "grid.pulse_s=0.35",
                                      "robot.outputs=[led=3]", "grid.orientation_wxyz=[1,0,0,0]"});
    check_program(lang, run, e);
  }
}

TEST(GridProgram, SmallerBoxAndAnExplicitOutput) {
  Expect e;
  e.lo = Eigen::Vector3d(800, -200, 100);
  e.hi = Eigen::Vector3d(1200, 200, 300);
  e.nodes = 5 * 5 * 3;
  e.led = 5;
  const CommandRun run =
      run_mimic("box", {"writer.plugin=abb_rapid", "grid.box_min_mm=[800,-200,100]",
                        "grid.box_max_mm=[1200,200,300]", "grid.led_output=5"});
  check_program(languages()[1], run, e);
}

void expect_failure(const CommandRun& run, const std::string& says) {
  EXPECT_NE(run.rc, 0) << run.log;
  EXPECT_NE(run.log.find(says), std::string::npos) << "expected '" << says << "' in\n" << run.log;
  EXPECT_FALSE(fs::exists(run.dir / "grid.csv")) << "grid.csv written by a failed run";
}

TEST(GridProgram, BadInputIsAnErrorAndWritesNothing) {
  expect_failure(run_mimic("fast", {"grid.speed_mm_s=2000"}), "exceeds the robot's limit");
  expect_failure(run_mimic("nosignal", {"grid.led_signal=flash"}),
                 "maps no output to signal 'flash'");
  expect_failure(run_mimic("outside", {"grid.box_max_mm=[1900,500,400]"}),
                 "is outside the envelope");
  expect_failure(run_mimic("corner", {"grid.box_max_mm=[1700,500]"}), "needs 3 numbers");
  expect_failure(run_mimic("quat", {"grid.orientation_wxyz=[1,1,0,0]"}), "not 1");
  // a UR controller has standard outputs 0-7 only: the writer refuses, and no grid.csv appears
  expect_failure(run_mimic("ur9", {"writer.plugin=urscript", "grid.led_output=9"}),
                 "not a standard digital output");
}

}  // namespace
