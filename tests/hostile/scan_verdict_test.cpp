// The parent's reading of a plugin scan: the child's reply and its real wait status (from forked
// children that exit, die of a signal, or reply), turned into the verdict a user reads.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <mimic/plugin_report.hpp>
#include <mimic/plugin_scan_reply.hpp>

namespace {

using Kind = mimic::PluginScanVerdict::Kind;

// The wait status of a child that runs `body` (which ends it).
template <class F>
int status_of(F body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0) {
  }
  return st;
}

const int kExited0 = status_of([] { ::_exit(0); });

TEST(ScanVerdict, ReadableReportIsOk) {
  mimic::PluginReport r;
  r.name = "fixture";
  r.doc = "a plugin";
  r.role = "sources";
  const std::string report = mimic::write_plugin_report(r);
  const auto v = mimic::scan_verdict("lib/x.so", {"ok\n" + report, false, false}, kExited0, 60);
  EXPECT_EQ(v.kind, Kind::ok) << v.reason;
  EXPECT_EQ(v.report, report);
}

TEST(ScanVerdict, UnreadableReportIsRefusedNamingTheFile) {
  const auto v =
      mimic::scan_verdict("lib/x.so", {"ok\nnot a report\n", false, false}, kExited0, 60);
  EXPECT_EQ(v.kind, Kind::refused);
  EXPECT_NE(v.reason.find("lib/x.so loaded but did not describe its stages readably"),
            std::string::npos)
      << v.reason;
}

TEST(ScanVerdict, RefusalPassesThePluginsReason) {
  const auto v = mimic::scan_verdict("lib/x.so", {"refused\nbuilt for another ABI", false, false},
                                     kExited0, 60);
  EXPECT_EQ(v.kind, Kind::refused);
  EXPECT_EQ(v.reason, "built for another ABI");
}

TEST(ScanVerdict, HangIsCrashedWithTheTimeout) {
  const int killed = status_of([] { ::kill(::getpid(), SIGKILL); });
  const auto v = mimic::scan_verdict("lib/x.so", {"", true, false}, killed, 60);
  EXPECT_EQ(v.kind, Kind::crashed);
  EXPECT_NE(v.reason.find("did not finish loading within 60 s"), std::string::npos) << v.reason;
}

TEST(ScanVerdict, SignalIsNamed) {
  const int segv = status_of([] {
    ::signal(SIGSEGV, SIG_DFL);
    ::kill(::getpid(), SIGSEGV);
  });
  ASSERT_TRUE(WIFSIGNALED(segv));
  const auto v = mimic::scan_verdict("lib/x.so", {"ok\n", false, false}, segv, 60);
  EXPECT_EQ(v.kind, Kind::crashed);
  EXPECT_NE(v.reason.find("crashed while being loaded (SIGSEGV"), std::string::npos) << v.reason;
}

TEST(ScanVerdict, ExitBeforeReplyingGivesTheExitStatus) {
  const int three = status_of([] { ::_exit(3); });
  const auto v = mimic::scan_verdict("lib/x.so", {"", false, false}, three, 60);
  EXPECT_EQ(v.kind, Kind::crashed);
  EXPECT_NE(v.reason.find("ended the process while being loaded (exit status 3)"),
            std::string::npos)
      << v.reason;
}

}  // namespace
