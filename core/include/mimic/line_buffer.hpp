// A line of text put together in a buffer on the stack and appended to its string once, for the
// files written a line at a time with a dozen numbers on each (robot programs, trajectory CSV):
// one std::string::append per line instead of one per number and separator (each a capacity
// check and a call to copy a few bytes). The numbers are exactly the text of the single-number
// functions: `fixed` is append_fixed (text_format.hpp), `printf_fixed` printf's "%.<digits>f".
// The number functions are inlined: with the digits known where they are called, the digit loops
// become straight code.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "mimic/fixed_chars.hpp"
#include "mimic/text_format.hpp"

namespace mimic {

// Usage: LineBuffer line(text); line.put("C").integer(n).put('=').fixed(x_mm, 3); line.flush();
// The text reaches `out` at flush(), and earlier whenever the buffer fills, so a line of any
// length comes out whole and in order. Not flushed on destruction: a line left unflushed (an
// exception thrown half-way) is dropped.
class LineBuffer {
 public:
  // The room one number may take: a fixed-point number longer than this is "too large" for
  // `fixed` and goes to printf for `printf_fixed`, as with the single-number functions.
  static constexpr size_t kNumberChars = 64;

  explicit LineBuffer(std::string& out) : out_(out) {}
  LineBuffer(const LineBuffer&) = delete;
  LineBuffer& operator=(const LineBuffer&) = delete;

  LineBuffer& put(char c) {
    if (end_ == buf_ + kCapacity) flush();
    *end_++ = c;
    return *this;
  }
  LineBuffer& put(std::string_view s) {
    if (s.size() > size_t(buf_ + kCapacity - end_)) {
      flush();
      if (s.size() > kCapacity) {
        out_.append(s);
        return *this;
      }
    }
    std::memcpy(end_, s.data(), s.size());
    end_ += s.size();
    return *this;
  }

  // `value` with `digits` digits after the point, '.' whatever the locale, never "-0.000", as
  // append_fixed writes it: throws std::runtime_error on a non-finite value and on one longer
  // than kNumberChars.
  [[gnu::always_inline]] LineBuffer& fixed(double value, int digits) {
    if (!std::isfinite(value)) throw std::runtime_error("a non-finite number cannot be written");
    make_room(kNumberChars);
    char* end = to_chars_fixed(end_, end_ + kNumberChars, value, digits, false);
    if (!end) throw std::runtime_error("a number too large to be written");
    end_ = end;
    return *this;
  }

  // fixed(value, digits) right-aligned in `width` (at most kNumberChars) characters, spaces
  // before it: "%*.*f" without "-0.000".
  [[gnu::always_inline]] LineBuffer& fixed(double value, int digits, size_t width) {
    if (width > kNumberChars) width = kNumberChars;
    make_room(kNumberChars + width);
    char* const start = end_;
    fixed(value, digits);
    const size_t n = size_t(end_ - start);
    if (n < width) {
      std::memmove(start + (width - n), start, n);
      std::memset(start, ' ', width - n);
      end_ = start + width;
    }
    return *this;
  }

  // printf's "%.<digits>f" of `value`, byte for byte: also "-0.0000", "nan", "-inf".
  [[gnu::always_inline]] LineBuffer& printf_fixed(double value, int digits) {
    make_room(kNumberChars);
    if (char* end = to_chars_fixed(end_, end_ + kNumberChars, value, digits)) {
      end_ = end;
    } else {  // longer than kNumberChars: rare enough for printf
      flush();
      out_ += strformat("%.*f", digits, value);
    }
    return *this;
  }

  // The decimal digits of `value`.
  LineBuffer& integer(long long value) {
    make_room(kIntegerChars);
    end_ = std::to_chars(end_, end_ + kIntegerChars, value).ptr;
    return *this;
  }

  // Appends what the buffer holds to `out` and empties it.
  void flush() {
    out_.append(buf_, size_t(end_ - buf_));
    end_ = buf_;
  }

 private:
  static constexpr size_t kCapacity = 256;
  static constexpr size_t kIntegerChars = 24;  // "-9223372036854775808" and then some

  void make_room(size_t n) {
    if (size_t(buf_ + kCapacity - end_) < n) flush();
  }

  std::string& out_;
  char buf_[kCapacity];
  char* end_ = buf_;
};

}  // namespace mimic
