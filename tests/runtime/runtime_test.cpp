// The scheduler: ordering, backpressure, the drop policy, end of stream, failures and stop
// requests (SIGINT on a real `mimic run`).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <mimic/runtime.hpp>
#include <thread>

#include "support/command.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> lines;
  std::stringstream ss(mimic_test::read_file(p));
  std::string l;
  while (std::getline(ss, l)) lines.push_back(l);
  return lines;
}

struct Loaded {
  mimic::Registry registry{{MIMIC_TEST_PLUGIN_DIR}};
  mimic::Pipeline pipeline;
};

std::unique_ptr<Loaded> load(const std::string& text, const fs::path& dir) {
  auto l = std::make_unique<Loaded>();
  mimic::Diagnostics diag;
  l->pipeline = mimic::load_pipeline_text(text, dir / "p.yaml", {}, l->registry, diag);
  EXPECT_TRUE(diag.ok()) << diag.str();
  return l;
}

mimic::RunResult run(const Loaded& l) {
  mimic::RunOptions o;
  o.progress = false;
  o.handle_signals = false;
  return mimic::run_pipeline(l.pipeline, o);
}

const mimic::EdgeStats& edge(const mimic::RunResult& r, const std::string& to) {
  for (const auto& e : r.edges)
    if (e.to == to) return e;
  throw std::runtime_error("no edge to " + to);
}

TEST(Runtime, PacketsArriveInOrderAndEndOfStreamReachesTheSink) {
  auto dir = mimic_test::temp_dir("order");
  auto l = load(R"(
version: 1
stages:
  source: {plugin: test_pose_source, count: 500}
  pass: {plugin: test_thrower, throw_at: -1, inputs: {poses: source.poses}, queue: 3}
  sink: {plugin: test_sink, path: out.txt, inputs: {poses: pass.poses}}
)",
                dir);
  auto r = run(*l);
  ASSERT_TRUE(r.ok) << r.error;
  auto lines = lines_of(dir / "out.txt");
  ASSERT_EQ(lines.size(), 501u);
  for (int i = 0; i < 500; ++i)
    EXPECT_EQ(lines[i], "pose " + std::to_string(i) + " " + std::to_string(double(i)));
  EXPECT_EQ(lines.back(), "end");
  EXPECT_EQ(r.source_packets, 500u);
}

TEST(Runtime, SlowStageBackpressuresABlockingSourceWithoutGrowth) {
  auto dir = mimic_test::temp_dir("backpressure");
  auto l = load(R"(
version: 1
stages:
  source: {plugin: test_frame_source, count: 200, policy: block}
  slow: {plugin: test_slow, delay_ms: 1, inputs: {frames: source.frames}, queue: 4}
  sink: {plugin: test_sink, path: out.txt, inputs: {frames: slow.frames}}
)",
                dir);
  auto r = run(*l);
  ASSERT_TRUE(r.ok) << r.error;
  const auto& e = edge(r, "slow.frames");
  EXPECT_EQ(e.delivered, 200u);
  EXPECT_EQ(e.dropped, 0u);
  EXPECT_LE(e.high_water, 4u);  // bounded: the source waited instead of queueing
  EXPECT_EQ(lines_of(dir / "out.txt").size(), 201u);
}

TEST(Runtime, LiveSourceDropsOldestFramesAndCountsThem) {
  auto dir = mimic_test::temp_dir("drop");
  auto l = load(R"(
version: 1
stages:
  source: {plugin: test_frame_source, count: 300, policy: drop_oldest}
  slow: {plugin: test_slow, delay_ms: 3, inputs: {frames: source.frames}, queue: 2}
  sink: {plugin: test_sink, path: out.txt, inputs: {frames: slow.frames}}
)",
                dir);
  auto r = run(*l);
  ASSERT_TRUE(r.ok) << r.error;
  const auto& e = edge(r, "slow.frames");
  EXPECT_GT(e.dropped, 0u);
  EXPECT_LE(e.high_water, 2u);
  auto lines = lines_of(dir / "out.txt");
  // Every frame is either delivered to the sink or counted as dropped: nothing silently lost.
  EXPECT_EQ(lines.size() - 1 + e.dropped, 300u);
  // Drop-oldest keeps the newest: the last frame always gets through.
  EXPECT_EQ(lines[lines.size() - 2], "frames 299");
}

TEST(Runtime, PoseEdgesNeverDropEvenBehindALiveSource) {
  auto dir = mimic_test::temp_dir("nodrop");
  auto l = load(R"(
version: 1
stages:
  source: {plugin: test_pose_source, count: 200, policy: drop_oldest}
  sink: {plugin: test_sink, path: out.txt, delay_ms: 1, queue: 2, inputs: {poses: source.poses}}
)",
                dir);
  auto r = run(*l);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(edge(r, "sink.poses").dropped, 0u);
  EXPECT_EQ(lines_of(dir / "out.txt").size(), 201u);
}

TEST(Runtime, AccumulatorEmitsAtEndOfStreamAndBatchStageRunsOnce) {
  auto dir = mimic_test::temp_dir("eos");
  auto l = load(R"(
version: 1
stages:
  source: {plugin: test_pose_source, count: 42}
  acc: {plugin: test_accumulator, inputs: {poses: source.poses}}
  sink: {plugin: test_sink, path: out.txt, inputs: {trajectory: acc.trajectory}}
)",
                dir);
  auto r = run(*l);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(lines_of(dir / "out.txt"), (std::vector<std::string>{"trajectory 42", "end"}));
}

const char* kThrowing = R"(
version: 1
stages:
  source: {plugin: test_pose_source, count: 10}
  thrower: {plugin: test_thrower, throw_at: 3, inputs: {poses: source.poses}}
  sink: {plugin: test_sink, path: out.txt, inputs: {poses: thrower.poses}}
  all: {plugin: test_sink, path: all.txt, inputs: {poses: source.poses}}
)";

TEST(Runtime, ThrowingStageStopsTheRunNamingStageAndPacket) {
  auto dir = mimic_test::temp_dir("throw");
  auto l = load(kThrowing, dir);
  auto r = run(*l);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error,
            "stage 'thrower' (test_thrower) failed on frame 3 (t = 0.120 s) at input 'poses': "
            "pose rejected on purpose");
  // The other stages flushed what they had.
  auto lines = lines_of(dir / "out.txt");
  EXPECT_EQ(lines, (std::vector<std::string>{"pose 0 0.000000", "pose 1 1.000000",
                                             "pose 2 2.000000", "end"}));
  EXPECT_EQ(lines_of(dir / "all.txt").back(), "end");
}

TEST(Runtime, CommandLineExitStatusOneAndStageNameOnFailure) {
  auto dir = mimic_test::temp_dir("throw-cli");
  std::ofstream(dir / "p.yaml") << kThrowing;
  auto r = mimic_test::run_command(std::string(MIMIC_CLI) + " run " + (dir / "p.yaml").string() +
                                   " --quiet --plugin-path " + MIMIC_TEST_PLUGIN_DIR);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("stage 'thrower' (test_thrower) failed on frame 3"), std::string::npos)
      << r.output;
}

// Starts `mimic run` on a long demonstration, interrupts it, and returns the exit status.
int interrupt_run(const fs::path& pipeline, int signals, int first_after_ms, int gap_ms) {
  pid_t pid = fork();
  if (pid == 0) {
    execl(MIMIC_CLI, MIMIC_CLI, "run", pipeline.c_str(), "--quiet", "--plugin-path",
          MIMIC_TEST_PLUGIN_DIR, static_cast<char*>(nullptr));
    _exit(127);
  }
  // The count starts when the run has installed its stop handlers (SigCgt in /proc), after the
  // plugin scan, whose length depends on the machine's load.
  const auto start = std::chrono::steady_clock::now();
  for (bool caught = false;
       !caught && std::chrono::steady_clock::now() - start < std::chrono::seconds(60);) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line))
      if (line.rfind("SigCgt:", 0) == 0)
        caught = (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1;
    if (!caught) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(first_after_ms));
  for (int i = 0; i < signals; ++i) {
    kill(pid, SIGINT);
    std::this_thread::sleep_for(std::chrono::milliseconds(gap_ms));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A live source (policy drop_oldest) stopped on request: the normal end of a demonstration.
TEST(Runtime, SigintStopsTheDemonstrationAndWritesCompleteOutputs) {
  auto dir = mimic_test::temp_dir("sigint");
  std::ofstream(dir / "p.yaml") << R"(
version: 1
stages:
  source: {plugin: test_pose_source, count: 1000000, delay_ms: 1, policy: drop_oldest}
  acc: {plugin: test_accumulator, inputs: {poses: source.poses}}
  sink: {plugin: test_sink, path: traj.txt, inputs: {trajectory: acc.trajectory}}
  raw: {plugin: test_sink, path: raw.txt, inputs: {poses: source.poses}}
)";
  EXPECT_EQ(interrupt_run(dir / "p.yaml", 1, 1500, 0), 0);
  auto traj = lines_of(dir / "traj.txt");
  ASSERT_EQ(traj.size(), 2u);
  EXPECT_EQ(traj[1], "end");
  int n = std::stoi(traj[0].substr(std::string("trajectory ").size()));
  EXPECT_GT(n, 10);
  // The raw sink got exactly the poses the accumulator got: nothing lost at the stop.
  EXPECT_EQ(lines_of(dir / "raw.txt").size(), size_t(n) + 1);
}

// Whether a stop ends a demonstration or cuts it short is the source's to say (Source::live()),
// also under policy block: the same source stopped the same way, live and not.
TEST(Runtime, ALiveSourceStoppedEndsTheRunAFiniteOneIsCutShort) {
  for (const bool live : {true, false}) {
    auto dir = mimic_test::temp_dir(live ? "stop_live" : "stop_finite");
    std::ofstream(dir / "p.yaml") << "version: 1\nstages:\n"
                                     "  source: {plugin: test_pose_source, count: 1000000, "
                                     "delay_ms: 1, policy: block, live: "
                                  << (live ? "true" : "false")
                                  << "}\n"
                                     "  acc: {plugin: test_accumulator, inputs: {poses: "
                                     "source.poses}}\n"
                                     "  sink: {plugin: test_sink, path: traj.txt, inputs: "
                                     "{trajectory: acc.trajectory}}\n";
    const int code = interrupt_run(dir / "p.yaml", 1, 1500, 0);
    if (live) {
      EXPECT_EQ(code, 0);
      const auto traj = lines_of(dir / "traj.txt");
      ASSERT_EQ(traj.size(), 2u);
      EXPECT_EQ(traj[1], "end");
    } else {
      EXPECT_EQ(code, 130);
      EXPECT_FALSE(fs::exists(dir / "traj.txt"));
    }
  }
}

TEST(Runtime, SecondSigintAborts) {
  auto dir = mimic_test::temp_dir("sigint2");
  std::ofstream(dir / "p.yaml") << R"(
version: 1
stages:
  source: {plugin: test_pose_source, count: 1000000}
  sink: {plugin: test_sink, path: out.txt, delay_ms: 200, inputs: {poses: source.poses}}
)";
  EXPECT_EQ(interrupt_run(dir / "p.yaml", 2, 800, 100), 130);
}

}  // namespace
