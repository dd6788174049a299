#include "mimic/sync_serial/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace mimic::sync_serial {

namespace {
std::runtime_error port_error(const std::string& path, const std::string& what) {
  return std::runtime_error("serial port " + path + ": " + what);
}
}  // namespace

SerialPort::SerialPort(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int e = errno;
    throw port_error(path, e == ENOENT   ? "does not exist (device unplugged, or another port?)"
                           : e == EACCES ? "permission denied (is the user in group dialout?)"
                                         : std::strerror(e));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw port_error(path, "in use by another program (a second mimic on the same device?)");
  }
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw port_error(path, "is not a serial port (" + std::string(std::strerror(errno)) + ")");
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, B115200);
  ::cfsetospeed(&t, B115200);
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw port_error(path, std::string("cannot be set to 115200 8N1: ") + std::strerror(e));
  }
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

std::string SerialPort::read(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, static_cast<int>(timeout_s * 1000));
  if (r < 0 && errno != EINTR) throw port_error(path_, std::strerror(errno));
  if (r <= 0) return {};
  char buf[512];
  const ssize_t n = ::read(fd_, buf, sizeof buf);
  if (n > 0) return std::string(buf, static_cast<size_t>(n));
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return {};
  // End of file, EIO or a hang-up: the other end is gone.
  throw port_error(path_, "closed by the device (unplugged, or the simulator ended)");
}

void SerialPort::write(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) {
        pollfd p{fd_, POLLOUT, 0};
        ::poll(&p, 1, 50);
        continue;
      }
      if (errno == EIO || errno == ENXIO || errno == EPIPE || errno == ENODEV)
        throw port_error(path_, "closed by the device (unplugged, or the simulator ended)");
      throw port_error(path_, std::string("write failed: ") + std::strerror(errno));
    }
    bytes.remove_prefix(static_cast<size_t>(n));
  }
}

}  // namespace mimic::sync_serial
