#include "mimic/sync_board/avr_board.hpp"

#include <cstdarg>
#include <cstdio>
#include <stdexcept>

extern "C" {
#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_cycle_timers.h>
#include <sim_elf.h>
#include <sim_irq.h>
}

namespace mimic::sync_board {

struct AvrBoard::Impl {
  avr_t* avr = nullptr;
  avr_irq_t* uart_in = nullptr;
  avr_irq_t* inputs[4] = {};
};

struct Callbacks {
  static void uart_out(avr_irq_t*, uint32_t value, void* param) {
    auto* b = static_cast<AvrBoard*>(param);
    b->from_device_.push_back({b->impl_->avr->cycle, b->maybe_corrupt(static_cast<char>(value))});
  }
  static void trigger(avr_irq_t*, uint32_t value, void* param) {
    record(static_cast<AvrBoard*>(param)->trigger_, static_cast<AvrBoard*>(param), value);
  }
  static void strobe(avr_irq_t*, uint32_t value, void* param) {
    record(static_cast<AvrBoard*>(param)->strobe_, static_cast<AvrBoard*>(param), value);
  }
  static void record(std::vector<PinChange>& pin, AvrBoard* b, uint32_t value) {
    const int level = value & 1;
    const int last = pin.empty() ? 0 : pin.back().level;
    if (level != last) pin.push_back({b->impl_->avr->cycle, level});
  }
  // The wire: one byte every kCyclesPerByte while bytes are queued.
  static avr_cycle_count_t feed(avr_t* avr, avr_cycle_count_t when, void* param) {
    auto* b = static_cast<AvrBoard*>(param);
    if (b->to_device_.empty()) return 0;
    const char c = b->maybe_corrupt(b->to_device_.front());
    b->to_device_.erase(0, 1);
    avr_raise_irq(b->impl_->uart_in, static_cast<uint8_t>(c));
    (void)avr;
    return b->to_device_.empty() ? 0 : when + kCyclesPerByte;
  }
  // The simulation runs as fast as it can: a sleeping core skips to its next event instead of
  // waiting for the wall clock (simavr's default).
  static void no_sleep(avr_t*, avr_cycle_count_t) {}
  // simavr's notes and warnings ("Loaded 6100 .text", the timer reprogrammed while stopped) are not
  // news for a test or a user.
  static void quiet_log(avr_t*, const int level, const char* format, va_list ap) {
    if (level > LOG_ERROR) return;
    std::vfprintf(stderr, format, ap);
  }
  // Bounds a sleeping core's jump to its next event, so that run_until() stops on time.
  static avr_cycle_count_t stop_here(avr_t*, avr_cycle_count_t, void*) { return 0; }
};

std::string AvrBoard::default_elf() {
#ifdef MIMIC_SYNC_ELF
  return MIMIC_SYNC_ELF;
#else
  return "mimic-sync.elf";
#endif
}

AvrBoard::AvrBoard(const std::string& elf_path) : impl_(std::make_unique<Impl>()), rng_(1) {
  avr_global_logger_set(Callbacks::quiet_log);
  elf_firmware_t fw{};
  if (elf_read_firmware(elf_path.c_str(), &fw) != 0)
    throw std::runtime_error("sync board: cannot read the firmware ELF " + elf_path);
  if (fw.mmcu[0] == 0) std::snprintf(fw.mmcu, sizeof fw.mmcu, "atmega328p");
  if (std::string(fw.mmcu) != "atmega328p")
    throw std::runtime_error("sync board: " + elf_path + " is built for " + fw.mmcu +
                             ", not the ATmega328P");
  fw.frequency = kFrequencyHz;
  avr_t* avr = avr_make_mcu_by_name(fw.mmcu);
  if (!avr) throw std::runtime_error("sync board: simavr does not know the ATmega328P");
  avr_init(avr);
  avr->log = LOG_ERROR;
  avr_load_firmware(avr, &fw);
  avr->sleep = Callbacks::no_sleep;
  impl_->avr = avr;

  uint32_t flags = 0;  // no console echo, no wall-clock sleeps while the firmware polls
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  impl_->uart_in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                          Callbacks::uart_out, this);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 1), Callbacks::trigger,
                          this);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 2), Callbacks::strobe,
                          this);
  for (int i = 0; i < 4; ++i) {
    impl_->inputs[i] = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('D'), 4 + i);
    avr_raise_irq(impl_->inputs[i], 1);  // inactive (high) from power-on
  }
}

AvrBoard::~AvrBoard() {
  if (impl_ && impl_->avr) {
    avr_terminate(impl_->avr);
    free(impl_->avr);
  }
}

uint64_t AvrBoard::cycle() const { return impl_->avr->cycle; }

void AvrBoard::run_until(uint64_t target) {
  avr_t* avr = impl_->avr;
  if (avr->cycle >= target) return;
  avr_cycle_timer_register(avr, target - avr->cycle, Callbacks::stop_here, this);
  while (avr->cycle < target) {
    const int state = avr_run(avr);
    if (state == cpu_Done || state == cpu_Crashed)
      throw std::runtime_error("sync board: the simulated core " +
                               std::string(state == cpu_Crashed ? "crashed" : "stopped") +
                               " at cycle " + std::to_string(avr->cycle));
  }
}

void AvrBoard::send(std::string_view bytes) {
  const bool idle = to_device_.empty();
  to_device_.append(bytes);
  if (idle && !to_device_.empty())
    avr_cycle_timer_register(impl_->avr, kCyclesPerByte, Callbacks::feed, this);
}

std::vector<SerialByte> AvrBoard::take_output() {
  std::vector<SerialByte> out;
  out.swap(from_device_);
  return out;
}

std::string AvrBoard::take_text() {
  std::string s;
  for (const auto& b : take_output()) s.push_back(b.byte);
  return s;
}

void AvrBoard::set_input(int input, bool active) {
  if (input < 0 || input > 3)
    throw std::invalid_argument("sync board: input " + std::to_string(input) + " is not 0..3");
  avr_raise_irq(impl_->inputs[input], active ? 0 : 1);
}

void AvrBoard::corrupt_bytes(double probability, uint32_t seed) {
  corrupt_probability_ = probability;
  rng_.seed(seed);
}

char AvrBoard::maybe_corrupt(char c) {
  if (corrupt_probability_ <= 0) return c;
  if (std::uniform_real_distribution<double>(0, 1)(rng_) >= corrupt_probability_) return c;
  ++corrupted_;
  const int delta = std::uniform_int_distribution<int>(1, 255)(rng_);
  return static_cast<char>((static_cast<uint8_t>(c) + delta) & 0xFF);
}

}  // namespace mimic::sync_board
