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
#include <mimic/sync_board/avr_board.hpp>
#include <string>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Press {
  int input = 0;
  double every_s = 1, hold_s = 0.2;
};

struct Args {
  std::string link, truth, firmware = mimic::sync_board::AvrBoard::default_elf();
  std::vector<Press> presses;
  double corrupt = 0, seconds = 0;
  uint32_t seed = 1;
};

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(stderr,
               "mimic-sync-sim: %s\nusage: mimic-sync-sim [--link PATH] [--press "
               "INPUT:EVERY_S:HOLD_S]... [--truth FILE] [--corrupt P] [--seed N] [--seconds S] "
               "[--firmware ELF]\n",
               problem.c_str());
  std::exit(2);
}

double number(const std::string& s, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end) usage(what + " needs a number, got '" + s + "'");
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(k + " needs a value");
      return argv[++i];
    };
    if (k == "--link") {
      a.link = value();
    } else if (k == "--truth") {
      a.truth = value();
    } else if (k == "--firmware") {
      a.firmware = value();
    } else if (k == "--corrupt") {
      a.corrupt = number(value(), k);
      if (a.corrupt < 0 || a.corrupt > 1) usage("--corrupt is a probability 0..1");
    } else if (k == "--seed") {
      a.seed = static_cast<uint32_t>(number(value(), k));
    } else if (k == "--seconds") {
      a.seconds = number(value(), k);
    } else if (k == "--press") {
      const std::string v = value();
      Press p;
      const auto c1 = v.find(':'), c2 = v.rfind(':');
      if (c1 == std::string::npos || c2 == c1) usage("--press wants INPUT:EVERY_S:HOLD_S");
      p.input = static_cast<int>(number(v.substr(0, c1), k));
      p.every_s = number(v.substr(c1 + 1, c2 - c1 - 1), k);
      p.hold_s = number(v.substr(c2 + 1), k);
      if (p.input < 0 || p.input > 3 || p.every_s <= 0 || p.hold_s <= 0 || p.hold_s >= p.every_s)
        usage("--press: input 0..3, 0 < HOLD_S < EVERY_S");
      a.presses.push_back(p);
    } else if (k == "--help" || k == "-h") {
      usage("the synchronisation firmware in simavr behind a pseudo-terminal");
    } else {
      usage("unknown argument '" + k + "'");
    }
  }
  return a;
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

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    mimic::sync_board::AvrBoard board(args.firmware);
    if (args.corrupt > 0) board.corrupt_bytes(args.corrupt, args.seed);
    std::string slave;
    int slave_fd = -1;
    const int master = open_pty(slave, slave_fd);
    if (!args.link.empty()) {
      std::error_code ec;
      std::filesystem::remove(args.link, ec);
      std::filesystem::create_symlink(slave, args.link);
    }
    std::FILE* truth = args.truth.empty() ? nullptr : std::fopen(args.truth.c_str(), "w");
    if (!args.truth.empty() && !truth) throw std::runtime_error("cannot write " + args.truth);
    std::printf("mimic-sync-sim: device on %s%s\n", slave.c_str(),
                args.link.empty() ? "" : (" (" + args.link + ")").c_str());
    std::fflush(stdout);

    const auto t0 = std::chrono::steady_clock::now();
    size_t triggers_logged = 0;
    std::vector<bool> pressed(args.presses.size(), false);
    while (!g_stop) {
      const double wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (args.seconds > 0 && wall_s >= args.seconds) break;
      // Inputs on their schedule, at simulated instants.
      const double sim_s = static_cast<double>(board.cycle()) / mimic::sync_board::kFrequencyHz;
      for (size_t i = 0; i < args.presses.size(); ++i) {
        const auto& p = args.presses[i];
        const bool want = std::fmod(sim_s, p.every_s) >= p.every_s - p.hold_s;
        if (want != pressed[i]) {
          pressed[i] = want;
          board.set_input(p.input, want);
          if (truth) std::fprintf(truth, "edge,%.7f,%d,%d\n", sim_s, p.input, want ? 1 : 0);
        }
      }
      board.run_until(
          static_cast<uint64_t>(std::min(wall_s, sim_s + 0.002) * mimic::sync_board::kFrequencyHz));
      if (truth) {
        const auto& trig = board.trigger();
        for (; triggers_logged < trig.size(); ++triggers_logged)
          if (trig[triggers_logged].level == 1)
            std::fprintf(
                truth, "trigger,%.7f\n",
                static_cast<double>(trig[triggers_logged].cycle) / mimic::sync_board::kFrequencyHz);
        std::fflush(truth);
      }
      char buf[256];
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n > 0) board.send(std::string_view(buf, static_cast<size_t>(n)));
      std::string out = board.take_text();
      if (!out.empty()) {
        const ssize_t w = ::write(master, out.data(), out.size());
        (void)w;  // a host that is not reading loses bytes, as on a real cable
      }
      // Behind the wall clock (a busy machine): catch up in 2 ms steps without sleeping.
      const double behind_s =
          wall_s - static_cast<double>(board.cycle()) / mimic::sync_board::kFrequencyHz;
      if (behind_s < 0.002) {
        pollfd pf{master, POLLIN, 0};
        ::poll(&pf, 1, 1);
      }
    }
    if (truth) std::fclose(truth);
    if (!args.link.empty()) std::filesystem::remove(args.link);
    ::close(slave_fd);
    ::close(master);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mimic-sync-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
