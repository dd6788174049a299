// A serial port opened raw at 115200 baud, 8 data bits, no parity, 1 stop bit (termios), or a
// pseudo-terminal standing in for one. One program at a time: the port is locked (flock), and a
// second opener is told the port is in use.
#pragma once

#include <string>
#include <string_view>

namespace mimic::sync_serial {

class SerialPort {
 public:
  // Throws std::runtime_error naming `path`: missing, not permitted, in use, not a terminal.
  explicit SerialPort(const std::string& path);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // What arrived within `timeout_s` (empty when nothing did); throws when the port has gone
  // (the device was unplugged, the simulator ended).
  std::string read(double timeout_s);
  void write(std::string_view bytes);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace mimic::sync_serial
