// mimic-sync-sim: the synchronisation device without the board. The built firmware runs in simavr
// at the speed of the wall clock; its UART is a pseudo-terminal that `sync_serial` opens like a
// real port. Inputs can be pressed on a schedule, and everything that happened on the simulated
// pins can be written out as ground truth.
//
//   mimic-sync-sim --link /tmp/ttySYNC [--press INPUT:EVERY_S:HOLD_S]... [--truth FILE]
//                  [--corrupt P] [--seed N] [--seconds S] [--firmware ELF]
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mimic/part_file.hpp>
#include <mimic/sync_board/avr_board.hpp>
#include <mimic/sync_sim/sim_args.hpp>
#include <mimic/text_format.hpp>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace sb = mimic::sync_board;
using mimic::sync_sim::Press;
using mimic::sync_sim::SimArgs;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(stderr,
               "mimic-sync-sim: %s\nusage: mimic-sync-sim [--link PATH] [--press "
               "INPUT:EVERY_S:HOLD_S]... [--truth FILE] [--corrupt P] [--seed N] [--seconds S] "
               "[--firmware ELF]\n",
               problem.c_str());
  std::exit(2);
}

// The master side of a fresh pseudo-terminal; the slave is kept open in raw mode so that nothing
// is echoed back to the device before (or between) hosts.
int open_pty(std::string& slave_path, int& slave_fd) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0)
    throw std::runtime_error(std::string("cannot create a pseudo-terminal: ") +
                             std::strerror(errno));
  slave_path = ::ptsname(master);
  slave_fd = ::open(slave_path.c_str(), O_RDWR | O_NOCTTY);
  termios t{};
  ::tcgetattr(slave_fd, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(slave_fd, TCSANOW, &t);
  ::fcntl(master, F_SETFL, O_NONBLOCK);
  return master;
}

double seconds_of(uint64_t cycle) { return static_cast<double>(cycle) / sb::kFrequencyHz; }

// --truth: every input edge and every rising trigger edge at its simulated instant, committed
// when the simulator ends normally.
class TruthLog {
 public:
  explicit TruthLog(const std::string& file) {
    if (!file.empty()) out_.emplace(file, "mimic-sync-sim");
  }
  void edge(double sim_s, int input, bool level) {
    if (out_) out_->stream() << mimic::strformat("edge,%.7f,%d,%d\n", sim_s, input, level ? 1 : 0);
  }
  // The trigger's rising edges not logged yet.
  void triggers(const sb::AvrBoard& board) {
    if (!out_) return;
    const auto& trig = board.trigger();
    for (; logged_ < trig.size(); ++logged_)
      if (trig[logged_].level == 1)
        out_->stream() << mimic::strformat("trigger,%.7f\n", seconds_of(trig[logged_].cycle));
  }
  void commit() {
    if (out_) out_->commit();
  }

 private:
  std::optional<mimic::PartFile> out_;
  size_t logged_ = 0;
};

// Inputs on their schedule, at simulated instants.
void drive_inputs(sb::AvrBoard& board, const std::vector<Press>& presses,
                  std::vector<bool>& pressed, TruthLog& truth) {
  const double sim_s = seconds_of(board.cycle());
  for (size_t i = 0; i < presses.size(); ++i) {
    const bool want = mimic::sync_sim::press_held(presses[i], sim_s);
    if (want == pressed[i]) continue;
    pressed[i] = want;
    board.set_input(presses[i].input, want);
    truth.edge(sim_s, presses[i].input, want);
  }
}

// Host bytes to the device's UART and its replies back; a host that is not reading loses
// bytes, as on a real cable.
void exchange_bytes(int master, sb::AvrBoard& board) {
  char buf[256];
  const ssize_t n = ::read(master, buf, sizeof buf);
  if (n > 0) board.send(std::string_view(buf, static_cast<size_t>(n)));
  const std::string out = board.take_text();
  if (!out.empty()) {
    const ssize_t w = ::write(master, out.data(), out.size());
    (void)w;
  }
}

// Until a signal or --seconds: the firmware runs in steps of at most 2 ms behind the wall clock.
void run(const SimArgs& args, sb::AvrBoard& board, int master, TruthLog& truth) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<bool> pressed(args.presses.size(), false);
  while (!g_stop) {
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (args.seconds > 0 && wall_s >= args.seconds) break;
    drive_inputs(board, args.presses, pressed, truth);
    const double sim_s = seconds_of(board.cycle());
    board.run_until(static_cast<uint64_t>(std::min(wall_s, sim_s + 0.002) * sb::kFrequencyHz));
    truth.triggers(board);
    exchange_bytes(master, board);
    // Behind the wall clock (a busy machine): catch up in 2 ms steps without sleeping.
    if (wall_s - seconds_of(board.cycle()) < 0.002) {
      pollfd pf{master, POLLIN, 0};
      ::poll(&pf, 1, 1);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  SimArgs args;
  try {
    args = mimic::sync_sim::parse_sim_args(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const mimic::sync_sim::UsageError& e) {
    usage(e.what());
  }
  if (args.firmware.empty()) args.firmware = sb::AvrBoard::default_elf();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    sb::AvrBoard board(args.firmware);
    if (args.corrupt > 0) board.corrupt_bytes(args.corrupt, args.seed);
    std::string slave;
    int slave_fd = -1;
    const int master = open_pty(slave, slave_fd);
    if (!args.link.empty()) {
      std::error_code ec;
      std::filesystem::remove(args.link, ec);
      std::filesystem::create_symlink(slave, args.link);
    }
    TruthLog truth(args.truth);
    std::printf("mimic-sync-sim: device on %s%s\n", slave.c_str(),
                args.link.empty() ? "" : (" (" + args.link + ")").c_str());
    std::fflush(stdout);
    run(args, board, master, truth);
    truth.commit();
    if (!args.link.empty()) std::filesystem::remove(args.link);
    ::close(slave_fd);
    ::close(master);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mimic-sync-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
