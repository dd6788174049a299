// Starting mimic-fake-cameras as a separate process (cameras are separate devices), for tests
// and measuring tools: the tool's "camera <i> <address> <id>" lines, its later lines ("removed
// 1"), and a clean stop.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace mimic::fake_cameras {

struct LaunchedCamera {
  int index = 0;
  std::string address;    // e.g. 127.18.7.1
  std::string device_id;  // what Aravis's discovery calls it, e.g. Aravis-Fake-T42-0
};

class FakeCamerasProcess {
 public:
  // Runs `tool` with `args` and waits up to `ready_timeout_s` for its "ready" line. Throws
  // std::runtime_error with the tool's output when it exits, fails or is not ready in time.
  FakeCamerasProcess(const std::filesystem::path& tool, const std::vector<std::string>& args,
                     double ready_timeout_s = 30.0);
  ~FakeCamerasProcess();
  FakeCamerasProcess(const FakeCamerasProcess&) = delete;
  FakeCamerasProcess& operator=(const FakeCamerasProcess&) = delete;

  const std::vector<LaunchedCamera>& cameras() const { return cameras_; }
  // "A0,A1": the cameras' addresses, for --set cameras.cameras=...
  std::string address_list() const;
  std::string id_list() const;
  // Waits for an output line starting with `prefix`; false when the tool ended or time ran out.
  bool wait_for_line(const std::string& prefix, double timeout_s);
  // SIGTERM, then waits for the exit (the tool writes its --truth file then); the exit status,
  // or -1 when it died of a signal.
  int stop();
  const std::string& output() const { return output_; }

 private:
  // Reads what is there within `timeout_s`; false at end of file.
  bool read_some(double timeout_s);

  pid_t pid_ = -1;
  int fd_ = -1;
  std::string output_;
  size_t scanned_ = 0;  // output_ before this offset has been searched for lines
  std::vector<LaunchedCamera> cameras_;
  int status_ = -1;
};

}  // namespace mimic::fake_cameras
