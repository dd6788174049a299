#include "mimic/sync_serial/protocol.hpp"

#include <charconv>

namespace mimic::sync_serial {

uint16_t crc16_xmodem(std::string_view bytes) {
  uint16_t crc = 0;
  for (unsigned char c : bytes) {
    crc = static_cast<uint16_t>(crc ^ (c << 8));
    for (int bit = 0; bit < 8; ++bit)
      crc = static_cast<uint16_t>(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
  }
  return crc;
}

std::string frame_line(std::string_view body) {
  static const char* hex = "0123456789ABCDEF";
  const uint16_t crc = crc16_xmodem(body);
  std::string line(body);
  line += '*';
  for (int shift = 12; shift >= 0; shift -= 4) line += hex[(crc >> shift) & 0xF];
  line += '\n';
  return line;
}

std::optional<std::string> checked_body(std::string_view line) {
  if (line.size() < 5 || line[line.size() - 5] != '*') return std::nullopt;
  unsigned value = 0;
  const char* first = line.data() + line.size() - 4;
  for (const char* p = first; p != line.data() + line.size(); ++p) {
    const char c = *p;
    int h = c >= '0' && c <= '9' ? c - '0' : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
    if (h < 0) return std::nullopt;
    value = value << 4 | static_cast<unsigned>(h);
  }
  const std::string_view body = line.substr(0, line.size() - 5);
  for (unsigned char c : body)
    if (c < 0x20 || c > 0x7E) return std::nullopt;
  if (crc16_xmodem(body) != value) return std::nullopt;
  return std::string(body);
}

void LineSplitter::feed(std::string_view bytes, std::vector<std::string>& lines) {
  for (char c : bytes) {
    if (c == '\n') {
      lines.push_back(std::move(partial_));
      partial_.clear();
    } else if (c != '\r') {
      partial_.push_back(c);
      if (partial_.size() > max_chars_) {
        lines.push_back(std::move(partial_));
        partial_.clear();
      }
    }
  }
}

std::vector<std::string> split_words(std::string_view body) {
  std::vector<std::string> words;
  size_t i = 0;
  while (i < body.size()) {
    while (i < body.size() && body[i] == ' ') ++i;
    size_t j = i;
    while (j < body.size() && body[j] != ' ') ++j;
    if (j > i) words.emplace_back(body.substr(i, j - i));
    i = j;
  }
  return words;
}

std::optional<int64_t> parse_integer(std::string_view word) {
  int64_t v = 0;
  auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return v;
}

std::optional<DeviceEdge> parse_edge(const std::vector<std::string>& words) {
  if (words.size() != 6 || words[0] != "EDGE") return std::nullopt;
  auto seq = parse_integer(words[1]), input = parse_integer(words[2]),
       level = parse_integer(words[3]), frame = parse_integer(words[4]),
       offset = parse_integer(words[5]);
  if (!seq || !input || !level || !frame || !offset) return std::nullopt;
  if (*seq < 0 || *seq > 65535 || *input < 0 || *input > 3 || (*level != 0 && *level != 1) ||
      *offset < 0 || *offset > 1'000'000)
    return std::nullopt;
  return DeviceEdge{static_cast<uint16_t>(*seq), static_cast<int>(*input), static_cast<int>(*level),
                    *frame, static_cast<uint32_t>(*offset)};
}

}  // namespace mimic::sync_serial
