// Reproducible programs: every writer's output for a fixed plan is compared byte for byte with a
// golden file under tests/writers/golden/<language>/. The golden files are not just the code's
// own output taken on trust: when they were generated (MIMIC_UPDATE_GOLDEN=1), and again in every
// run, they are read back by the independent readers (readers.hpp), which check each format's
// structure and give the moves, outputs and waits that are compared here with the plan.
// The header dates come from SOURCE_DATE_EPOCH, as the reproducible-builds convention has it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "mimic/abb_rapid/abb_rapid.hpp"
#include "mimic/fanuc_ls/fanuc_ls.hpp"
#include "mimic/kuka_krl/kuka_krl.hpp"
#include "mimic/motoman_inform/motoman_inform.hpp"
#include "mimic/program_text.hpp"
#include "mimic/urscript/urscript.hpp"
#include "writers/sample_plan.hpp"
#include "writers/writer_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using mimic::MotionPlan;
using mimic::PlanStep;
using mimic::RobotProgram;
using mimic::testing::every_writer;
using mimic::testing::ReadProgram;
using mimic::testing::ReadStep;

// 2026-12-15 10:30:00 UTC
constexpr const char* kEpoch = "1797330600";

// Two short passes; the last move of the first pass is blended into the output switch, so that
// the positioned output of every language is in the golden files.
MotionPlan golden_plan() {
  MotionPlan plan = mimic::testing::sample_plan(2, 6);
  plan.name = "golden";
  plan.pl_mm = {0, 5, 10, 25, 50, 100, 200, 400, 800};
  for (size_t i = 0; i + 2 < plan.steps.size(); ++i)
    if (plan.steps[i].kind == PlanStep::Kind::move &&
        plan.steps[i + 1].kind == PlanStep::Kind::set_output &&
        plan.steps[i + 2].kind == PlanStep::Kind::set_output) {
      plan.steps[i].move.blend_mm = 12;  // pass 0 ends: spray off, pass 1: spray on
      break;
    }
  return plan;
}

fs::path golden_dir(const std::string& language) {
  return fs::path(MIMIC_SOURCE_DIR) / "tests" / "writers" / "golden" / language;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The golden program: every file of the folder; the main file is the one the writer names.
RobotProgram golden_program(const std::string& language, const std::string& main_file) {
  RobotProgram g;
  g.language = language;
  g.main_file = main_file;
  std::set<fs::path> files;
  for (const auto& e : fs::directory_iterator(golden_dir(language))) files.insert(e.path());
  for (const auto& p : files) g.files.push_back({p.filename().string(), read_bytes(p)});
  return g;
}

// The moves, outputs and waits the reader found, in the plan's order, within the formats'
// rounding (MOTOMAN adds a zone-entry move after a blended switch point; it lies on the path
// between the switch point and the next target).
void expect_plan(const MotionPlan& plan, const ReadProgram& read, const std::string& language) {
  size_t r = 0;
  for (size_t i = 0; i < plan.steps.size(); ++i, ++r) {
    ASSERT_LT(r, read.steps.size()) << language << ": the program ends early";
    const auto& p = plan.steps[i];
    const auto& here = read.steps[r];
    if (language == "motoman_inform" && here.kind == ReadStep::Kind::move &&
        (p.kind != PlanStep::Kind::move || (here.position_mm - p.move.position_mm).norm() > 0.01))
      ++r;  // the zone-entry point
    ASSERT_LT(r, read.steps.size());
    const auto& s = read.steps[r];
    switch (p.kind) {
      case PlanStep::Kind::move:
        ASSERT_EQ(s.kind, ReadStep::Kind::move) << language << " step " << i;
        EXPECT_LT((s.position_mm - p.move.position_mm).norm(), 0.01) << language << " step " << i;
        break;
      case PlanStep::Kind::set_output:
        ASSERT_EQ(s.kind, ReadStep::Kind::output) << language << " step " << i;
        EXPECT_EQ(s.on, p.set_output.on) << language << " step " << i;
        break;
      case PlanStep::Kind::wait:
        ASSERT_EQ(s.kind, ReadStep::Kind::wait) << language << " step " << i;
        EXPECT_NEAR(s.wait_s, p.wait.duration_s, 0.006) << language << " step " << i;
        break;
    }
  }
  EXPECT_EQ(r, read.steps.size()) << language << ": steps beyond the plan";
}

class Golden : public ::testing::Test {
 protected:
  void SetUp() override { setenv("SOURCE_DATE_EPOCH", kEpoch, 1); }
  void TearDown() override { unsetenv("SOURCE_DATE_EPOCH"); }
};

TEST_F(Golden, EveryWriterMatchesItsGoldenFilesAndTheyReadBack) {
  const MotionPlan plan = golden_plan();
  const bool update = std::getenv("MIMIC_UPDATE_GOLDEN") != nullptr;
  for (const auto& lang : every_writer()) {
    const RobotProgram prog = lang.write(plan);
    if (update) {
      fs::remove_all(golden_dir(lang.name));
      fs::create_directories(golden_dir(lang.name));
      for (const auto& f : prog.files)
        std::ofstream(golden_dir(lang.name) / f.name, std::ios::binary) << f.content;
    }
    const RobotProgram golden = golden_program(lang.name, prog.main_file);
    // the golden files themselves pass the independent reader and hold the plan
    ReadProgram read;
    ASSERT_NO_THROW(read = lang.read(golden)) << lang.name;
    expect_plan(plan, read, lang.name);
    // and today's output is byte for byte the golden one
    ASSERT_EQ(prog.files.size(), golden.files.size()) << lang.name;
    for (const auto& f : prog.files) {
      const auto it = std::find_if(golden.files.begin(), golden.files.end(),
                                   [&](const auto& g) { return g.name == f.name; });
      ASSERT_NE(it, golden.files.end()) << lang.name << ": no golden " << f.name;
      EXPECT_EQ(f.content, it->content) << lang.name << " " << f.name
                                        << " differs from its golden file (MIMIC_UPDATE_GOLDEN=1 "
                                           "regenerates; review the diff)";
    }
  }
}

TEST_F(Golden, SameInputSameBytesAndTheDateFromSourceDateEpoch) {
  const MotionPlan plan = golden_plan();
  for (const auto& lang : every_writer()) {
    const RobotProgram a = lang.write(plan), b = lang.write(plan);
    ASSERT_EQ(a.files.size(), b.files.size());
    for (size_t i = 0; i < a.files.size(); ++i) EXPECT_EQ(a.files[i].content, b.files[i].content);
  }
  // 1797330600 s after 1970-01-01 is 2026-12-15 10:30 UTC (date -u -d @1797330600)
  const RobotProgram jbi = mimic::motoman::write(plan, {});
  EXPECT_NE(jbi.files[0].content.find("///DATE 2026/12/15 10:30\r\n"), std::string::npos);
  const RobotProgram ls = mimic::fanuc::write(plan, {});
  EXPECT_NE(ls.files[0].content.find("CREATE\t\t= DATE 26-12-15  TIME 00:00:00;"),
            std::string::npos);
  setenv("SOURCE_DATE_EPOCH", "yesterday", 1);
  try {
    mimic::motoman::write(plan, {});
    ADD_FAILURE() << "a malformed SOURCE_DATE_EPOCH was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("SOURCE_DATE_EPOCH='yesterday'"), std::string::npos)
        << e.what();
  }
}

TEST(OutputsLeftOn, AreFoundAndSwitchedOff) {
  MotionPlan plan = mimic::testing::sample_plan(2, 4);
  plan.steps.push_back(mimic::testing::output_step(2, true));  // on, never off
  plan.steps.push_back(mimic::testing::move_step({1000, 0, 200}, {1, 0, 0, 0}, 100, 0));
  const auto left = mimic::outputs_left_on(plan);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].output, 2);
  mimic::switch_off_at_end(plan, left);
  const ReadProgram r = mimic::testing::read_motoman(mimic::motoman::write(plan, {}));
  ASSERT_EQ(r.steps.back().kind, ReadStep::Kind::output);
  EXPECT_EQ(r.steps.back().output, 2);
  EXPECT_FALSE(r.steps.back().on);
  EXPECT_TRUE(mimic::outputs_left_on(plan).empty());
}

}  // namespace
