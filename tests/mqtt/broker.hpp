// A real Mosquitto broker for the tests, on a free loopback port, started and stopped by the test
// (mosquitto 2: `listener PORT 127.0.0.1` and `allow_anonymous true` in a config file), and
// mosquitto_sub as an independent subscriber.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <memory>
#include <sstream>

#include "recording/take_test_util.hpp"

namespace mqtt_test {

using take_test::Child;
namespace fs = std::filesystem;

inline std::string tool(const std::string& name) {
  for (const char* dir : {"/usr/sbin/", "/usr/bin/", "/usr/local/sbin/", "/usr/local/bin/"})
    if (fs::exists(std::string(dir) + name)) return std::string(dir) + name;
  return name;
}

inline int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

inline bool port_open(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  close(fd);
  return ok;
}

class Broker {
 public:
  Broker(const fs::path& dir, const std::string& extra_config = "", int port = 0,
         bool anonymous = true)
      : dir_(dir), port_(port ? port : free_port()) {
    conf_ = dir_ / ("mosquitto-" + std::to_string(port_) + ".conf");
    take_test::write_text(conf_, "listener " + std::to_string(port_) +
                                     " 127.0.0.1\nallow_anonymous " +
                                     (anonymous ? "true" : "false") + "\n" + extra_config);
  }
  // False when the broker did not start listening within 10 s (the test then fails).
  bool start() {
    proc_ = std::make_unique<Child>(
        std::vector<std::string>{tool("mosquitto"), "-c", conf_.string()},
        dir_ / ("mosquitto-" + std::to_string(port_) + "-" + std::to_string(starts_++) + ".log"));
    for (int i = 0; i < 1000; ++i) {
      if (port_open(port_)) return true;
      if (proc_->wait(0.01) >= 0) return false;
    }
    return false;
  }
  void stop() {
    if (!proc_) return;
    proc_->signal(SIGTERM);
    if (proc_->wait(10) < 0) proc_->kill_now();
    proc_.reset();
  }
  ~Broker() { stop(); }
  int port() const { return port_; }
  std::string log() const { return proc_ ? mimic_test::read_file(proc_->log) : std::string(); }

 private:
  fs::path dir_, conf_;
  int port_;
  int starts_ = 0;
  std::unique_ptr<Child> proc_;
};

// mosquitto_sub -v on `topic`, its output in a file; ready once the broker acknowledged the
// subscription.
class Subscriber {
 public:
  Subscriber(const fs::path& log, int port, const std::string& topic = "mimic/#")
      // stdbuf: mosquitto_sub's stdout is a file here, and its lines must arrive as they come.
      : proc_({tool("stdbuf"), "-oL", tool("mosquitto_sub"), "-d", "-v", "-h", "127.0.0.1", "-p",
               std::to_string(port), "-t", topic},
              log) {}
  bool ready() { return proc_.wait_for_log("SUBACK", 10); }
  // The payloads received on `topic`, in order.
  std::vector<std::string> messages(const std::string& topic) const {
    std::vector<std::string> out;
    std::istringstream in(mimic_test::read_file(proc_.log));
    std::string line;
    while (std::getline(in, line))
      if (line.rfind(topic + " ", 0) == 0) out.push_back(line.substr(topic.size() + 1));
    return out;
  }
  // Waits until `n` messages arrived on `topic`, up to timeout_s.
  bool wait_for(const std::string& topic, size_t n, double timeout_s) const {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (messages(topic).size() >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return messages(topic).size() >= n;
  }
  const fs::path& log() const { return proc_.log; }

 private:
  Child proc_;
};

}  // namespace mqtt_test
