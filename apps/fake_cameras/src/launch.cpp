#include "mimic/fake_cameras/launch.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace mimic::fake_cameras {

namespace {

using Clock = std::chrono::steady_clock;

std::string join_field(const std::vector<LaunchedCamera>& cams, std::string LaunchedCamera::*f) {
  std::string s;
  for (const auto& c : cams) s += (s.empty() ? "" : ",") + c.*f;
  return s;
}

}  // namespace

FakeCamerasProcess::FakeCamerasProcess(const std::filesystem::path& tool,
                                       const std::vector<std::string>& args,
                                       double ready_timeout_s) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("cannot create a pipe for " + tool.string());
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  std::vector<std::string> argv_s{tool.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawn(&pid_, tool.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  fd_ = fds[0];
  if (rc != 0) {
    close(fd_);
    fd_ = -1;
    pid_ = -1;
    throw std::runtime_error("cannot start " + tool.string());
  }
  if (!wait_for_line("ready", ready_timeout_s)) {
    const int status = stop();
    throw std::runtime_error(tool.filename().string() + " did not get ready (exit status " +
                             std::to_string(status) + "); its output:\n" + output_);
  }
  std::istringstream lines(output_);
  std::string word;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream l(line);
    LaunchedCamera c;
    if (l >> word && word == "camera" && l >> c.index >> c.address >> c.device_id)
      cameras_.push_back(c);
  }
}

FakeCamerasProcess::~FakeCamerasProcess() { stop(); }

std::string FakeCamerasProcess::address_list() const {
  return join_field(cameras_, &LaunchedCamera::address);
}
std::string FakeCamerasProcess::id_list() const {
  return join_field(cameras_, &LaunchedCamera::device_id);
}

bool FakeCamerasProcess::read_some(double timeout_s) {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  const int n = poll(&p, 1, static_cast<int>(timeout_s * 1000));
  if (n <= 0) return true;
  char buf[4096];
  const ssize_t got = read(fd_, buf, sizeof buf);
  if (got <= 0) {
    close(fd_);
    fd_ = -1;
    return false;
  }
  output_.append(buf, static_cast<size_t>(got));
  return true;
}

bool FakeCamerasProcess::wait_for_line(const std::string& prefix, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(timeout_s));
  for (;;) {
    // Complete lines only.
    size_t nl;
    while ((nl = output_.find('\n', scanned_)) != std::string::npos) {
      const std::string line = output_.substr(scanned_, nl - scanned_);
      scanned_ = nl + 1;
      if (line.rfind(prefix, 0) == 0) return true;
    }
    const double left = std::chrono::duration<double>(end - Clock::now()).count();
    if (left <= 0 || !read_some(std::min(left, 0.1))) return false;
  }
}

int FakeCamerasProcess::stop() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    // The tool ends within a frame period or two; one that does not is killed.
    const auto end = Clock::now() + std::chrono::seconds(10);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() > end) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      read_some(0.05);
    }
    while (read_some(0.0) && fd_ >= 0) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 0) <= 0) break;
    }
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
  }
  if (fd_ >= 0) {
    close(fd_);
    fd_ = -1;
  }
  return status_;
}

}  // namespace mimic::fake_cameras
