// The take report and the operator's panel, each checked by an independent program: numpy reads
// the take for the report, Python's urllib speaks HTTP to the server, chromium runs the panel.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

struct CommandResult {
  int status = -1;
  std::string output;
};

CommandResult run(const std::string& cmd) {
  CommandResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  r.status = pclose(p);
  return r;
}

const std::string kTests = std::string(MIMIC_SOURCE_DIR) + "/tests/panel/";
const std::string kWork = MIMIC_PANEL_WORK_DIR;

TEST(Report, MatchesTheTakeFilesReadByNumpy) {
  const CommandResult r = run(std::string(MIMIC_REFERENCE_PYTHON) + " " + kTests +
                              "report_test.py " + MIMIC_CLI + " " + kWork + "/report-work");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("failures: 0"), std::string::npos) << r.output;
}

TEST(Serve, AnswersBadHttpInputAndKeepsTheRunGoing) {
  const CommandResult r = run(std::string(MIMIC_REFERENCE_PYTHON) + " " + kTests + "http_test.py " +
                              MIMIC_CLI + " " + kWork + "/http-work");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("failures: 0"), std::string::npos) << r.output;
}

// Fails (never skips) when chromium or playwright-core cannot be started.
TEST(Panel, StartStopAndTheReportInChromium) {
  const CommandResult r = run("node " + kTests + "browser_test.mjs " + MIMIC_CLI + " " + kWork +
                              "/browser-work " + MIMIC_PANEL_NODE_DIR + " " + kWork + "/artefacts");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("failures: 0"), std::string::npos) << r.output;
  std::printf("%s", r.output.c_str());
}

}  // namespace
