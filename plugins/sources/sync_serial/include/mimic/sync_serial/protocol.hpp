// The synchronisation device's line protocol, version 1 (docs/sync-protocol.md): ASCII lines
// `BODY*XXXX\n`, where XXXX is the CRC-16/XMODEM (polynomial 0x1021, initial value 0) of BODY in
// upper-case hex. Plain functions on strings, shared by the host link, the tests and the tools.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mimic::sync_serial {

inline constexpr int kProtocolVersion = 1;
inline constexpr size_t kMaxLineChars = 63;  // the device's receive line, without the newline

uint16_t crc16_xmodem(std::string_view bytes);

// `body*XXXX\n`.
std::string frame_line(std::string_view body);

// One received line without its newline: the body when the checksum matches, else nullopt.
std::optional<std::string> checked_body(std::string_view line);

// Splits a byte stream into lines; a line longer than `max_chars` is cut and returned as it is
// (its checksum then fails). Carriage returns are dropped.
class LineSplitter {
 public:
  explicit LineSplitter(size_t max_chars = 200) : max_chars_(max_chars) {}
  void feed(std::string_view bytes, std::vector<std::string>& lines);

 private:
  std::string partial_;
  size_t max_chars_;
};

// A checked device line, split into words: `OK START`, `ERR range WIDTH ...`, `TICK 42`,
// `EDGE seq input level frame offset_us`, `STATE ...`, `BOOT mimic-sync 1 cause`.
struct DeviceEdge {
  uint16_t seq = 0;
  int input = 0;
  int level = 0;
  int64_t frame = 0;
  uint32_t offset_us = 0;
};

std::vector<std::string> split_words(std::string_view body);
// Parses an EDGE body; nullopt when it is not a well-formed edge.
std::optional<DeviceEdge> parse_edge(const std::vector<std::string>& words);
// A decimal integer word, or nullopt.
std::optional<int64_t> parse_integer(std::string_view word);

}  // namespace mimic::sync_serial
