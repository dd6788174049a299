// mimic synchronisation device (thesis §3.3.4, Fig. 3.8; §5.1): one ATmega328P fires the cameras'
// trigger line and the marker's LED strobe in the same instant, time-stamps the operator's tool
// inputs against the frame counter, and talks the line protocol of docs/sync-protocol.md.
//
// Timing comes from Timer1 alone: fast PWM mode 14 (TOP = ICR1), clocked at F_CPU/64 = 250 kHz
// (one tick = 4 us). The output-compare units drive OC1A (trigger) and OC1B (strobe) in hardware,
// so neither edge depends on code running at that instant:
//   - strobe, OC1B non-inverting: high for ticks [0, width) of every period;
//   - trigger, delay 0: OC1A non-inverting, high for [0, TRIGGER_TICKS);
//   - trigger, delay d > 0: OC1A inverting, high for [P - d, P), so it rises d before the strobe
//     and falls as the strobe rises.
// Frame n's trigger rises at T0 + n * P, where T0 is the first trigger after START.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>
#include <stdint.h>
#include <string.h>
#include <util/atomic.h>
#include <util/crc16.h>

#define PROTOCOL_VERSION 1
#define TICKS_PER_S 250000UL  // F_CPU / 64
#define US_PER_TICK 4
#define TRIGGER_TICKS 25        // 100 us trigger pulse when the strobe is not delayed
#define MIN_GAP_TICKS 25        // the strobe ends at least 100 us before the next trigger
#define RETRANSMIT_US 100000UL  // an unacknowledged edge is sent again after 100 ms

// Port B: PB1 = OC1A (Arduino D9) trigger, PB2 = OC1B (D10) strobe, PB5 (D13) running LED.
#define PIN_TRIGGER PB1
#define PIN_STROBE PB2
#define PIN_RUNNING PB5
// Port D: PD4..PD7 (Arduino D4..D7) the four inputs, active low with the internal pull-ups.
#define INPUT_SHIFT 4
#define INPUT_COUNT 4
#define INPUT_MASK 0xF0

// ---- configuration (changed only while stopped) ----
static uint16_t period_ticks = 10000;  // 25 Hz
static uint16_t rate_hz = 25;
static uint16_t width_ticks = 750;  // 3 ms
static uint16_t delay_ticks = 0;
static uint16_t tick_every = 1;
static uint16_t watchdog_ms = 1000;
static uint16_t debounce_ticks = 500;  // 2 ms
static uint16_t session = 0;

// ---- timer state ----
volatile uint32_t periods;  // Timer1 overflows since it was (re)programmed (named in asm below)
static volatile uint8_t running;
static volatile uint8_t start_pending;
static volatile uint32_t start_period;  // `periods` when the outputs were connected
static uint32_t host_seen_period;       // `periods` at the last valid host line
static uint32_t next_tick_frame;
static uint32_t stopped_frames;  // frames of the last run, repeated to a STOP sent again

// ---- serial ----
#define RX_SIZE 64
#define TX_SIZE 128
static volatile uint8_t rx_buf[RX_SIZE];
static volatile uint8_t rx_head, rx_tail;
static volatile uint8_t tx_buf[TX_SIZE];
static volatile uint8_t tx_head, tx_tail;

// ---- inputs ----
struct input_state {
  uint8_t stable;   // debounced level (1 = active)
  uint8_t pending;  // a change waits for the debounce time
  int32_t frame;    // time stamp of the first transition of the pending change
  uint32_t offset_ticks;
  uint32_t last_change;  // tick clock of the latest transition
};
static struct input_state inputs[INPUT_COUNT];
static uint8_t raw_levels;  // levels after the latest processed capture (1 = active)

struct capture {
  uint16_t tau;
  uint32_t n;
  uint8_t levels;  // PIND as read
};
#define CAPTURES 16
static volatile struct capture captures[CAPTURES];
static volatile uint8_t cap_head, cap_tail, cap_lost;

#define EDGE_QUEUE 8
struct edge {
  uint16_t seq;
  uint8_t input, level;
  int32_t frame;
  uint32_t offset_us;
  uint32_t sent_period;
};
static struct edge edges[EDGE_QUEUE];
static uint8_t edge_count;
static uint16_t edge_seq;

// Reads the period count and the counter as one instant; interrupts must be off. An overflow
// that is flagged but not yet serviced counts, and the counter is then read again after the wrap.
static void timer_now(uint32_t* n, uint16_t* tau) {
  uint32_t c = periods;
  uint16_t t = TCNT1;
  if (TIFR1 & (1 << TOV1)) {
    t = TCNT1;
    ++c;
  }
  *n = c;
  *tau = t;
}

// Ticks since the timer was programmed, modulo 2^32 (enough for differences below 4.7 h).
static uint32_t tick_clock(uint32_t n, uint16_t tau) { return n * period_ticks + tau; }

// Frame and offset of the instant (n, tau): rel = (n - p0 - 1) P + tau + d (see the header).
static void frame_of(uint32_t n, uint16_t tau, int32_t* frame, uint32_t* offset_ticks) {
  int32_t k = (int32_t)(n - start_period) - 1;
  uint32_t off = (uint32_t)tau + delay_ticks;
  if (off >= period_ticks) {
    off -= period_ticks;
    ++k;
  }
  *frame = k;
  *offset_ticks = off;
}

// The instant now, taken with interrupts off for a few cycles only (an input edge waiting for its
// ISR meanwhile is time-stamped that much later); the arithmetic runs with interrupts on.
struct instant {
  uint32_t n;
  uint16_t tau;
  uint8_t running;
};
static struct instant snapshot(void) {
  struct instant s;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    timer_now(&s.n, &s.tau);
    s.running = running;
  }
  return s;
}

// start_period is written once, before `running` becomes 1, so it is stable when read here.
static uint32_t frames_at(struct instant s) {
  if (!s.running) return 0;
  int32_t frame;
  uint32_t off;
  frame_of(s.n, s.tau, &frame, &off);
  return frame < 0 ? 0 : (uint32_t)frame + 1;
}

static uint32_t frames_triggered(void) { return frames_at(snapshot()); }

// Input edges are time-stamped by their interrupt, so every other interrupt is kept short or lets
// it in early: an edge waits at most for the longest stretch with interrupts off (about 40 cycles,
// 2.5 us) plus its own 8 cycles before the counter is read.

// periods += 1 in 36 cycles; no register but r24 and SREG is touched.
ISR(TIMER1_OVF_vect, ISR_NAKED) {
  __asm__ __volatile__(
      "push r24\n\t"
      "in r24, __SREG__\n\t"
      "push r24\n\t"
      "lds r24, periods\n\t"
      "subi r24, 0xFF\n\t"  // + 1; the carry chain below adds the overflow
      "sts periods, r24\n\t"
      "lds r24, periods+1\n\t"
      "sbci r24, 0xFF\n\t"
      "sts periods+1, r24\n\t"
      "lds r24, periods+2\n\t"
      "sbci r24, 0xFF\n\t"
      "sts periods+2, r24\n\t"
      "lds r24, periods+3\n\t"
      "sbci r24, 0xFF\n\t"
      "sts periods+3, r24\n\t"
      "pop r24\n\t"
      "out __SREG__, r24\n\t"
      "pop r24\n\t"
      "reti\n\t");
}

// The strobe has just ended: a START connects the outputs here, so that the first edge on either
// line is a whole trigger (the next one) and never a cut pulse. Interruptible: the overflow is
// half a period away.
ISR(TIMER1_COMPB_vect, ISR_NOBLOCK) {
  if (start_pending) {
    uint8_t com_a = delay_ticks ? ((1 << COM1A1) | (1 << COM1A0)) : (1 << COM1A1);
    TCCR1A = (1 << WGM11) | com_a | (1 << COM1B1);
    start_period = periods;
    running = 1;
    start_pending = 0;
    PORTB |= (1 << PIN_RUNNING);
  }
}

// An input change: the counter is read by the first instructions of the vector (8 cycles after
// the edge when nothing else runs), then pcint_capture() stores the instant and the pin levels;
// the main loop debounces (poll_captures).
volatile uint16_t pcint_tau;
void __vector_pcint_capture(void) __attribute__((signal, used, externally_visible));
ISR(PCINT2_vect, ISR_NAKED) {
  __asm__ __volatile__(
      "push r24\n\t"
      "lds r24, %[tl]\n\t"  // the low byte first: it latches the high byte
      "sts pcint_tau, r24\n\t"
      "lds r24, %[th]\n\t"
      "sts pcint_tau+1, r24\n\t"
      "pop r24\n\t"
      "jmp __vector_pcint_capture\n\t" ::[tl] "i"(_SFR_MEM_ADDR(TCNT1L)),
      [th] "i"(_SFR_MEM_ADDR(TCNT1H)));
}
void __vector_pcint_capture(void) {
  uint16_t tau = pcint_tau;
  uint8_t levels = PIND;
  uint32_t n = periods;
  // An overflow flagged but not yet serviced counts when the counter was read after the wrap.
  if ((TIFR1 & (1 << TOV1)) && tau < (period_ticks >> 1)) ++n;
  uint8_t next = (uint8_t)((cap_head + 1) % CAPTURES);
  if (next == cap_tail) {
    cap_lost = 1;
    return;
  }
  captures[cap_head].tau = tau;
  captures[cap_head].n = n;
  captures[cap_head].levels = levels;
  cap_head = next;
}

// The serial interrupts mask themselves, then let other interrupts in while they work.
ISR(USART_RX_vect) {
  uint8_t status = UCSR0A;
  uint8_t c = UDR0;
  UCSR0B &= ~(1 << RXCIE0);
  sei();
  if (status & ((1 << FE0) | (1 << DOR0))) c = 0x01;  // a framing error spoils the line
  uint8_t next = (uint8_t)((rx_head + 1) % RX_SIZE);
  if (next != rx_tail) {
    rx_buf[rx_head] = c;
    rx_head = next;
  }
  cli();
  UCSR0B |= (1 << RXCIE0);
}

ISR(USART_UDRE_vect) {
  UCSR0B &= ~(1 << UDRIE0);
  sei();
  uint8_t more = 0;
  if (tx_head != tx_tail) {
    UDR0 = tx_buf[tx_tail];
    tx_tail = (uint8_t)((tx_tail + 1) % TX_SIZE);
    more = 1;
  }
  cli();
  if (more) UCSR0B |= (1 << UDRIE0);
}

static uint8_t tx_free(void) {
  uint8_t used;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { used = (uint8_t)((tx_head + TX_SIZE - tx_tail) % TX_SIZE); }
  return (uint8_t)(TX_SIZE - 1 - used);
}

static void tx_put(uint8_t c) {
  while (tx_free() == 0) wdt_reset();
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    tx_buf[tx_head] = c;
    tx_head = (uint8_t)((tx_head + 1) % TX_SIZE);
    UCSR0B |= (1 << UDRIE0);
  }
}

static const char hex_digits[] = "0123456789ABCDEF";

// Sends `body*XXXX\n` (CRC-16/XMODEM of the body, docs/sync-protocol.md). With `droppable`, a
// line that does not fit the transmit buffer now is skipped instead of waited for.
static uint8_t send_line(const char* body, uint8_t droppable) {
  uint8_t len = (uint8_t)strlen(body);
  if (droppable && tx_free() < len + 6) return 0;
  uint16_t crc = 0;
  for (uint8_t i = 0; i < len; ++i) {
    crc = _crc_xmodem_update(crc, (uint8_t)body[i]);
    tx_put((uint8_t)body[i]);
  }
  tx_put('*');
  for (int8_t s = 12; s >= 0; s -= 4) tx_put((uint8_t)hex_digits[(crc >> s) & 0xF]);
  tx_put('\n');
  return 1;
}

// ---- small text builder (no printf: it would triple the flash) ----
static char out[64];
static uint8_t out_len;
static void put_str(const char* s) {
  while (*s && out_len < sizeof out - 1) out[out_len++] = *s++;
  out[out_len] = 0;
}
static void put_u32(uint32_t v) {
  char digits[11];
  uint8_t n = 0;
  do {
    digits[n++] = (char)('0' + v % 10);
    v /= 10;
  } while (v);
  while (n && out_len < sizeof out - 1) out[out_len++] = digits[--n];
  out[out_len] = 0;
}
static void put_i32(int32_t v) {
  if (v < 0) {
    put_str("-");
    put_u32((uint32_t)(-v));
  } else {
    put_u32((uint32_t)v);
  }
}
static void begin(const char* s) {
  out_len = 0;
  out[0] = 0;
  put_str(s);
}
static void sp_u32(uint32_t v) {
  put_str(" ");
  put_u32(v);
}

static void send_error(const char* code, const char* command, const char* text) {
  begin("ERR ");
  put_str(code);
  if (command) {
    put_str(" ");
    put_str(command);
  }
  if (text) {
    put_str(" ");
    put_str(text);
  }
  send_line(out, 0);
}

// ---- outputs ----
static void outputs_off(void) {
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    TCCR1A = (1 << WGM11);  // OC1A/OC1B disconnected: the pins follow PORTB, which is low
    PORTB &= ~((1 << PIN_TRIGGER) | (1 << PIN_STROBE) | (1 << PIN_RUNNING));
    running = 0;
    start_pending = 0;
  }
}

// Programs Timer1 from the configuration; the outputs stay disconnected.
static void timer_program(void) {
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    TCCR1B = 0;
    TCCR1A = (1 << WGM11);
    ICR1 = period_ticks - 1;
    OCR1A =
        delay_ticks ? (uint16_t)(period_ticks - delay_ticks - 1) : (uint16_t)(TRIGGER_TICKS - 1);
    OCR1B = width_ticks - 1;
    TCNT1 = 0;
    periods = 0;
    TIFR1 = (1 << TOV1) | (1 << OCF1A) | (1 << OCF1B);
    TIMSK1 = (1 << TOIE1) | (1 << OCIE1B);
    GTCCR = (1 << PSRSYNC);  // restart the prescaler: the first tick is a whole one
    TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11) | (1 << CS10);
    host_seen_period = 0;
  }
}

// The strobe may use at most a quarter of the period (the LEDs are overdriven, thesis §3.3.4),
// and the delayed strobe must end MIN_GAP_TICKS before the next trigger.
static uint8_t config_fits(uint16_t p, uint16_t w, uint16_t d) {
  if ((uint32_t)w * 4 > p) return 0;
  if ((uint32_t)d + w + MIN_GAP_TICKS > p) return 0;
  if (d == 0 && w < 1) return 0;
  return 1;
}

// ---- commands ----
static uint8_t parse_u32(const char** s, uint32_t* v) {
  while (**s == ' ') ++*s;
  if (**s < '0' || **s > '9') return 0;
  uint32_t x = 0;
  while (**s >= '0' && **s <= '9') {
    if (x > 100000000UL) return 0;
    x = x * 10 + (uint32_t)(**s - '0');
    ++*s;
  }
  *v = x;
  return 1;
}

static uint8_t at_end(const char* s) {
  while (*s == ' ') ++s;
  return *s == 0;
}

static void send_state(void) {
  begin("STATE ");
  put_u32(running || start_pending);
  sp_u32(rate_hz);
  sp_u32((uint32_t)width_ticks * US_PER_TICK);
  sp_u32((uint32_t)delay_ticks * US_PER_TICK);
  sp_u32(tick_every);
  sp_u32(watchdog_ms);
  sp_u32((uint32_t)debounce_ticks * US_PER_TICK);
  sp_u32(frames_triggered());
  sp_u32(session);
  send_line(out, 0);
}

static void reply_ok(const char* command) {
  begin("OK ");
  put_str(command);
  send_line(out, 0);
}

static void drop_acked(uint16_t seq) {
  uint8_t kept = 0;
  for (uint8_t i = 0; i < edge_count; ++i)
    if ((int16_t)(edges[i].seq - seq) > 0) edges[kept++] = edges[i];
  edge_count = kept;
}

// Applies a setting command `name value` with range [lo, hi]; returns 1 when the name matched.
static uint8_t setting(const char* name, const char* cmd, const char* args, uint32_t lo,
                       uint32_t hi, const char* range_text) {
  if (strcmp(cmd, name) != 0) return 0;
  uint32_t v;
  if (!parse_u32(&args, &v) || !at_end(args)) {
    send_error("syntax", name, "needs one whole number");
    return 1;
  }
  if (v < lo || v > hi) {
    send_error("range", name, range_text);
    return 1;
  }
  uint8_t timing = !strcmp(name, "RATE") || !strcmp(name, "WIDTH") || !strcmp(name, "DELAY");
  if (timing && (running || start_pending)) {
    send_error("state", name, "stop first");
    return 1;
  }
  uint16_t p = period_ticks, w = width_ticks, d = delay_ticks;
  if (!strcmp(name, "RATE")) p = (uint16_t)((TICKS_PER_S + v / 2) / v);
  if (!strcmp(name, "WIDTH")) w = (uint16_t)((v + US_PER_TICK / 2) / US_PER_TICK);
  if (!strcmp(name, "DELAY")) d = (uint16_t)((v + US_PER_TICK / 2) / US_PER_TICK);
  if (timing && !config_fits(p, w, d)) {
    send_error("range", name, "strobe over 1/4 period or into next trigger");
    return 1;
  }
  if (!strcmp(name, "RATE")) rate_hz = (uint16_t)v;
  if (!strcmp(name, "TICKS")) tick_every = (uint16_t)v;
  if (!strcmp(name, "WATCHDOG")) watchdog_ms = (uint16_t)v;
  if (!strcmp(name, "DEBOUNCE")) debounce_ticks = (uint16_t)(v / US_PER_TICK);
  period_ticks = p;
  width_ticks = w;
  delay_ticks = d;
  if (timing) timer_program();
  begin("OK ");
  put_str(name);
  sp_u32(v);
  send_line(out, 0);
  return 1;
}

static void execute(char* body) {
  char* args = body;
  while (*args && *args != ' ') ++args;
  if (*args) *args++ = 0;
  const char* cmd = body;
  if (!strcmp(cmd, "HELLO")) {
    uint32_t v;
    if (!parse_u32((const char**)&args, &v) || !at_end(args)) {
      send_error("syntax", cmd, "needs the protocol version");
    } else if (v != PROTOCOL_VERSION) {
      outputs_off();
      send_error("version", cmd, "device speaks 1");
    } else {
      outputs_off();  // a new host takes over: nothing runs until it says START
      edge_count = 0;
      ++session;
      begin("OK HELLO 1");
      sp_u32(session);
      send_line(out, 0);
    }
  } else if (!strcmp(cmd, "START") && at_end(args)) {
    if (!running && !start_pending) {
      timer_program();
      next_tick_frame = 0;
      stopped_frames = 0;
      edge_count = 0;
      edge_seq = 0;  // the first edge of a run is 1
      for (uint8_t i = 0; i < INPUT_COUNT; ++i) inputs[i].pending = 0;
      start_pending = 1;
    }
    reply_ok("START");
  } else if (!strcmp(cmd, "STOP") && at_end(args)) {
    if (running) stopped_frames = frames_triggered();
    outputs_off();
    begin("OK STOP");
    sp_u32(stopped_frames);
    sp_u32(edge_seq);  // the host waits for every edge up to this one
    send_line(out, 0);
  } else if (!strcmp(cmd, "QUERY") && at_end(args)) {
    send_state();
  } else if (!strcmp(cmd, "PING") && at_end(args)) {
    begin("OK PING");
    sp_u32(frames_triggered());
    send_line(out, 0);
  } else if (!strcmp(cmd, "ACK")) {
    uint32_t seq;
    if (!parse_u32((const char**)&args, &seq) || !at_end(args) || seq > 65535)
      send_error("syntax", cmd, "needs one sequence number");
    else
      drop_acked((uint16_t)seq);  // no reply: the host does not wait for one
  } else if (setting("RATE", cmd, args, 5, 250, "5..250 Hz") ||
             setting("WIDTH", cmd, args, 100, 20000, "100..20000 us") ||
             setting("DELAY", cmd, args, 0, 20000, "0..20000 us") ||
             setting("TICKS", cmd, args, 0, 1000, "0..1000 frames") ||
             setting("WATCHDOG", cmd, args, 100, 60000, "100..60000 ms") ||
             setting("DEBOUNCE", cmd, args, 0, 50000, "0..50000 us")) {
  } else {
    send_error("syntax", cmd, "unknown command or arguments");
  }
}

static uint8_t hex_value(char c) {
  if (c >= '0' && c <= '9') return (uint8_t)(c - '0');
  if (c >= 'A' && c <= 'F') return (uint8_t)(c - 'A' + 10);
  if (c >= 'a' && c <= 'f') return (uint8_t)(c - 'a' + 10);
  return 0xFF;
}

// One received line: checksum, then the command. Every valid line feeds the host watchdog.
static void handle_line(char* line, uint8_t len, uint8_t overflow, uint8_t garbled) {
  if (overflow) {
    send_error("overflow", 0, "line longer than 63 characters");
    return;
  }
  if (len < 6 || line[len - 5] != '*' || garbled) {
    send_error("checksum", 0, "missing or damaged");
    return;
  }
  uint16_t want = 0;
  for (uint8_t i = len - 4; i < len; ++i) {
    uint8_t h = hex_value(line[i]);
    if (h == 0xFF) {
      send_error("checksum", 0, "missing or damaged");
      return;
    }
    want = (uint16_t)(want << 4 | h);
  }
  uint16_t crc = 0;
  for (uint8_t i = 0; i < len - 5; ++i) crc = _crc_xmodem_update(crc, (uint8_t)line[i]);
  if (crc != want) {
    send_error("checksum", 0, "does not match the line");
    return;
  }
  line[len - 5] = 0;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { host_seen_period = periods; }
  execute(line);
}

static char line[64];
static uint8_t line_len, line_overflow, line_garbled;

static void poll_serial(void) {
  for (;;) {
    uint8_t c;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
      if (rx_tail == rx_head) return;
      c = rx_buf[rx_tail];
      rx_tail = (uint8_t)((rx_tail + 1) % RX_SIZE);
    }
    if (c == '\n') {
      line[line_len] = 0;
      handle_line(line, line_len, line_overflow, line_garbled);
      line_len = line_overflow = line_garbled = 0;
    } else if (c == '\r') {
    } else if (line_len < sizeof line - 1) {
      if (c < 0x20 || c > 0x7E) line_garbled = 1;
      line[line_len++] = (char)c;
    } else {
      line_overflow = 1;
    }
  }
}

static void send_edge(struct edge* e, uint32_t now_period) {
  begin("EDGE");
  sp_u32(e->seq);
  sp_u32(e->input);
  sp_u32(e->level);
  put_str(" ");
  put_i32(e->frame);
  sp_u32(e->offset_us);
  if (send_line(out, 1)) e->sent_period = now_period;
}

// Applies the captured input changes in order (ISR above).
static void poll_captures(void) {
  for (;;) {
    struct capture c;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
      if (cap_tail == cap_head) return;
      c.tau = captures[cap_tail].tau;
      c.n = captures[cap_tail].n;
      c.levels = captures[cap_tail].levels;
      cap_tail = (uint8_t)((cap_tail + 1) % CAPTURES);
    }
    uint8_t now = (uint8_t)(~c.levels & INPUT_MASK) >> INPUT_SHIFT;  // active low
    uint8_t changed = now ^ raw_levels;
    raw_levels = now;
    uint32_t clock = tick_clock(c.n, c.tau);
    for (uint8_t i = 0; i < INPUT_COUNT; ++i) {
      if (!(changed & (1 << i))) continue;
      struct input_state* in = &inputs[i];
      in->last_change = clock;
      if (!in->pending && ((now >> i) & 1) != in->stable) {
        in->pending = 1;
        frame_of(c.n, c.tau, &in->frame, &in->offset_ticks);
      }
    }
  }
}

// Debounce: a change counts once the input has been steady for debounce_ticks; it is time-stamped
// at its first transition (ISR above).
static void poll_inputs(uint32_t now_clock, uint32_t now_period) {
  for (uint8_t i = 0; i < INPUT_COUNT; ++i) {
    uint8_t ready = 0, level = 0;
    int32_t frame = 0;
    uint32_t off = 0;
    struct input_state* in = &inputs[i];
    if (in->pending && now_clock - in->last_change >= debounce_ticks) {
      level = (raw_levels >> i) & 1;
      in->pending = 0;
      if (level != in->stable) {
        in->stable = level;
        ready = 1;
        frame = in->frame;
        off = in->offset_ticks;
      }
    }
    if (!ready || !running) continue;
    if (edge_count == EDGE_QUEUE) {
      send_error("overflow", "EDGE", "host does not acknowledge edges");
      continue;
    }
    struct edge* e = &edges[edge_count++];
    e->seq = ++edge_seq;
    e->input = i;
    e->level = level;
    e->frame = frame;
    // The counter is read 8 cycles after the edge (up to about 45 when another interrupt holds
    // it off) and truncated to whole ticks: the offset is 0..4 us early, or up to 3 us late.
    e->offset_us = off * US_PER_TICK;
    send_edge(e, now_period);
  }
}

static uint8_t inputs_pending(void) {
  if (cap_head != cap_tail) return 1;
  for (uint8_t i = 0; i < INPUT_COUNT; ++i)
    if (inputs[i].pending) return 1;
  return 0;
}

static void poll_timing(void) {
  // Captures first: the instant below is then later than every change applied.
  poll_captures();
  if (cap_lost) {
    cap_lost = 0;
    send_error("overflow", "EDGE", "inputs change faster than they can be time-stamped");
  }
  struct instant now = snapshot();
  uint32_t n = now.n;
  uint16_t tau = now.tau;
  uint32_t frames = frames_at(now);
  poll_inputs(tick_clock(n, tau), n);
  // Unacknowledged edges go out again, also after STOP, until the host has them all.
  uint32_t retransmit_periods = (RETRANSMIT_US / US_PER_TICK + period_ticks - 1) / period_ticks;
  for (uint8_t i = 0; i < edge_count; ++i)
    if (n - edges[i].sent_period >= retransmit_periods) send_edge(&edges[i], n);
  if (!running) return;
  uint32_t watchdog_periods =
      ((uint32_t)watchdog_ms * (TICKS_PER_S / 1000) + period_ticks - 1) / period_ticks;
  if (n - host_seen_period >= watchdog_periods) {
    stopped_frames = frames;
    outputs_off();
    begin("ERR watchdog ");
    put_u32(watchdog_ms);
    put_str(" ms without a valid line: strobe off at frame");
    sp_u32(frames);
    send_line(out, 0);
    return;
  }
  if (tick_every && frames > next_tick_frame) {
    uint32_t latest = frames - 1;
    begin("TICK");
    sp_u32(latest);
    if (send_line(out, 1)) next_tick_frame = (latest / tick_every + 1) * tick_every;
  }
}

int main(void) {
  uint8_t reset_cause = MCUSR;
  MCUSR = 0;
  wdt_enable(WDTO_500MS);  // a hung firmware resets, and a reset leaves every output low

  DDRB = (1 << PIN_TRIGGER) | (1 << PIN_STROBE) | (1 << PIN_RUNNING);
  PORTB = 0;
  DDRD &= (uint8_t)~INPUT_MASK;
  PORTD |= INPUT_MASK;  // pull-ups: an open input reads inactive
  PCMSK2 = INPUT_MASK;
  PCICR = (1 << PCIE2);

  UCSR0A = (1 << U2X0);  // double speed first: the divider below is read with it
  UBRR0 = 16;  // 115200 baud at 16 MHz with double speed (2.1 % fast, within the UART's margin)
  UCSR0B = (1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0);
  UCSR0C = (1 << UCSZ01) | (1 << UCSZ00);

  timer_program();
  raw_levels = (uint8_t)(~PIND & INPUT_MASK) >> INPUT_SHIFT;
  for (uint8_t i = 0; i < INPUT_COUNT; ++i) inputs[i].stable = (raw_levels >> i) & 1;
  sei();

  begin("BOOT mimic-sync 1");
  sp_u32(reset_cause);
  send_line(out, 0);

  set_sleep_mode(SLEEP_MODE_IDLE);
  for (;;) {
    wdt_reset();
    poll_serial();
    poll_timing();
    // Sleep until the next interrupt (timer, serial, input) unless a debounce is running.
    cli();
    if (rx_head == rx_tail && !inputs_pending()) {
      sleep_enable();
      sei();
      sleep_cpu();
      sleep_disable();
    }
    sei();
  }
}
