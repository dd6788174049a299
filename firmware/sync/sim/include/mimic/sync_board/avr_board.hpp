// The synchronisation board in simavr: the built firmware ELF on a simulated ATmega328P at 16 MHz,
// with its UART as a byte queue in each direction (paced at 115200 baud, 10 bits a byte), the
// trigger and strobe pins recorded with the cycle of every change, and the four inputs driven by
// the caller. Time is the simulated cycle count; nothing here waits on the wall clock.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace mimic::sync_board {

inline constexpr uint64_t kFrequencyHz = 16'000'000;
inline constexpr uint64_t kCyclesPerTimerTick = 64;  // Timer1 prescaler: one tick = 4 us
inline constexpr uint64_t kCyclesPerByte = kFrequencyHz * 10 / 115'200;

struct PinChange {
  uint64_t cycle = 0;
  int level = 0;
};

struct SerialByte {
  uint64_t cycle = 0;  // when the byte left the device's UART
  char byte = 0;
};

class AvrBoard {
 public:
  // Loads `elf_path` (the built firmware by default); throws std::runtime_error naming the file
  // when it cannot be read or is not an ATmega328P image.
  explicit AvrBoard(const std::string& elf_path = default_elf());
  ~AvrBoard();
  AvrBoard(const AvrBoard&) = delete;
  AvrBoard& operator=(const AvrBoard&) = delete;

  static std::string default_elf();

  uint64_t cycle() const;
  // Runs the simulated core up to `cycle` (or a little past, by one instruction); throws when the
  // core crashed or stopped.
  void run_until(uint64_t cycle);
  void run_for_us(double us) { run_until(cycle() + static_cast<uint64_t>(us * 16.0)); }

  // Host -> device bytes, sent on the wire one after another from now on.
  void send(std::string_view bytes);
  bool sending() const { return !to_device_.empty(); }
  // Device -> host bytes since the last call.
  std::vector<SerialByte> take_output();
  std::string take_text();

  // Digital inputs 0..3 (PD4..PD7, active low on the board): `active` pulls the pin low.
  void set_input(int input, bool active);

  // Recorded changes of the trigger (PB1, OC1A) and strobe (PB2, OC1B) pins since the start.
  const std::vector<PinChange>& trigger() const { return trigger_; }
  const std::vector<PinChange>& strobe() const { return strobe_; }
  int trigger_level() const { return trigger_.empty() ? 0 : trigger_.back().level; }
  int strobe_level() const { return strobe_.empty() ? 0 : strobe_.back().level; }

  // Replaces each byte on the wire, in either direction, by another random byte with probability
  // `probability` (a noisy cable).
  void corrupt_bytes(double probability, uint32_t seed);
  uint64_t corrupted_bytes() const { return corrupted_; }

  // Implementation details reachable from simavr's C callbacks.
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  std::string to_device_;
  std::vector<SerialByte> from_device_;
  std::vector<PinChange> trigger_, strobe_;
  double corrupt_probability_ = 0.0;
  std::mt19937 rng_;
  uint64_t corrupted_ = 0;

  char maybe_corrupt(char c);
  friend struct Callbacks;
};

}  // namespace mimic::sync_board
