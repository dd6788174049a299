// mimic-sync-sim's command line and its input schedule, on plain data.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mimic::sync_sim {

// Input `input` is held for the last `hold_s` of every `every_s` of simulated time.
struct Press {
  int input = 0;
  double every_s = 1, hold_s = 0.2;
};

struct SimArgs {
  std::string link, truth;
  std::string firmware;  // empty: the built firmware (AvrBoard::default_elf)
  std::vector<Press> presses;
  double corrupt = 0, seconds = 0;
  uint32_t seed = 1;
};

// A command line the simulator cannot run with (the message names the flag); --help too.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// argv[1..]; throws UsageError.
SimArgs parse_sim_args(const std::vector<std::string>& args);

// Whether `p`'s input is held at simulated time `sim_s`.
bool press_held(const Press& p, double sim_s);

}  // namespace mimic::sync_sim
