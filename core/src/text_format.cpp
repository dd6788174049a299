#include "mimic/text_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

namespace mimic {

std::string strformat(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out;
  if (n > 0) {
    out.resize(static_cast<size_t>(n));
    // The buffer holds n + 1 characters (std::string keeps room for the terminator).
    std::vsnprintf(out.data(), out.size() + 1, format, again);
  }
  va_end(again);
  return out;
}

std::string fixed(double value, int digits) { return strformat("%.*f", digits, value); }

void append_fixed(std::string& out, double value, int digits) {
  if (!std::isfinite(value)) throw std::runtime_error("a non-finite number cannot be written");
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, digits);
  if (r.ec != std::errc()) throw std::runtime_error("a number too large to be written");
  const char* b = buf;
  if (*b == '-') {  // "-0.000" is written "0.000"
    bool zero = true;
    for (const char* c = b + 1; c < r.ptr; ++c) zero = zero && (*c == '0' || *c == '.');
    if (zero) ++b;
  }
  out.append(b, size_t(r.ptr - b));
}

void append_int(std::string& out, long long value) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) out += separator;
    out += items[i];
  }
  return out;
}

}  // namespace mimic
