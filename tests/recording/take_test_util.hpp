// Helpers for the take tests: pipelines written to a temporary folder, the mimic command run in
// the foreground or as a child that a test can kill, and poses compared bit for bit.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mimic/packets/pose.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support/command.hpp"

extern char** environ;

namespace take_test {

namespace fs = std::filesystem;

inline fs::path fresh_dir(const std::string& name) { return mimic_test::temp_dir("take-" + name); }

inline std::string src(const std::string& rel) { return std::string(MIMIC_SOURCE_DIR) + "/" + rel; }

// The head of a test pipeline: the demonstrator's rig and marker as its resources.
inline std::string demonstrator_head() {
  return "version: 1\n"
         "resources:\n"
         "  rig: {kind: rig_calibration, calibration: " +
         src("pipelines/rigs/demonstrator.yaml") +
         "}\n"
         "  marker: {kind: marker_model, file: " +
         src("pipelines/markers/dodecahedron20.yaml") +
         "}\n"
         "stages:\n";
}

inline fs::path write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

inline mimic_test::CommandResult run_mimic(const std::string& args) {
  return mimic_test::run_command(std::string(MIMIC_CLI) + " " + args);
}

// A child process (argv[0] is the program), its stdout and stderr into `log`.
struct Child {
  pid_t pid = -1;
  fs::path log;
  Child(const std::vector<std::string>& argv, const fs::path& log_file) : log(log_file) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Child() { kill_now(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  // Waits until the log contains `text`, up to timeout_s; false when it never did or the child
  // ended first.
  bool wait_for_log(const std::string& text, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (mimic_test::read_file(log).find(text) != std::string::npos) return true;
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        return mimic_test::read_file(log).find(text) != std::string::npos;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  // Exit status (128 + signal for a signal), or -1 when it did not end within timeout_s.
  int wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (pid > 0 && std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return -1;
  }
  void signal(int sig) const {
    if (pid > 0) ::kill(pid, sig);
  }
  void kill_now() {
    if (pid <= 0) return;
    ::kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    pid = -1;
  }
};

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The numbers of a pose, in a fixed order.
inline std::array<double, 9> numbers(const mimic::MarkerPose& p) {
  return {p.t_s,
          p.position_mm.x(),
          p.position_mm.y(),
          p.position_mm.z(),
          p.orientation.w(),
          p.orientation.x(),
          p.orientation.y(),
          p.orientation.z(),
          p.rms_px};
}

// Every number of two poses, bit for bit (NaN equal to NaN).
inline bool identical(const mimic::MarkerPose& a, const mimic::MarkerPose& b) {
  const auto x = numbers(a), y = numbers(b);
  for (size_t i = 0; i < x.size(); ++i)
    if (!same_bits(x[i], y[i]) && !(std::isnan(x[i]) && std::isnan(y[i]))) return false;
  return a.frame == b.frame && a.status == b.status && a.leds_used == b.leds_used &&
         a.lost_reason == b.lost_reason;
}

inline double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace take_test
