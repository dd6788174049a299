// The synchronisation device without the board, for the tests that need one: mimic-sync-sim (the
// real firmware in simavr behind a pseudo-terminal) as a child process. A test asks `up()` and
// fails when the device did not come up.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace mimic_test {

class SyncSimulator {
 public:
  // `extra`: further mimic-sync-sim options (--press INPUT:EVERY_S:HOLD_S, --corrupt P, ...).
  SyncSimulator(const std::filesystem::path& dir, std::vector<std::string> extra = {})
      : link(dir / "ttySYNC"), truth(dir / "truth.csv") {
    std::filesystem::remove(link);
    std::vector<std::string> args = {MIMIC_BINARY_DIR "/bin/mimic-sync-sim", "--link",
                                     link.string(), "--truth", truth.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    for (int i = 0; i < 500 && !up(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  SyncSimulator(const SyncSimulator&) = delete;
  SyncSimulator& operator=(const SyncSimulator&) = delete;
  ~SyncSimulator() { stop(); }

  bool up() const { return std::filesystem::exists(link); }
  // Ends the simulator; its truth file is complete afterwards.
  void stop(int sig = SIGTERM) {
    if (pid_ > 0) {
      ::kill(pid_, sig);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }

  const std::filesystem::path link;   // the device's port, for sync_serial's `port`
  const std::filesystem::path truth;  // what happened on the simulated pins (--truth)

 private:
  pid_t pid_ = -1;
};

}  // namespace mimic_test
