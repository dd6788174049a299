// Fixed-point text of a double exactly as printf's "%.<digits>f" writes it (correctly rounded,
// ties to even, '.' whatever the locale), fast for the numbers robot programs and CSV files hold:
// where |v| * 10^digits is below 2^52 and not within a few units in the last place of a half, the
// nearest integer of the scaled double is the correctly rounded result (the product is off by at
// most half a unit in the last place), and it is written with integer conversions; every other
// value goes to std::to_chars (the same digits, more slowly).
#pragma once

#include <bit>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <system_error>

namespace mimic {

namespace fixed_chars_detail {

// The last `count` decimal digits of n (zero-padded), written backwards so that they end at
// `end`, two at a time; returns where they start, and leaves in n what is left of it. U is
// uint32_t where n fits (cheaper divisions by 100) or uint64_t.
template <typename U>
[[gnu::always_inline]] inline char* put_digits_before(char* end, U& n, int count) {
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  for (; count >= 2; count -= 2, n /= 100) {
    end -= 2;
    const size_t pair = 2 * size_t(n % 100);
    end[0] = kPairs[pair];
    end[1] = kPairs[pair + 1];
  }
  if (count == 1) {
    *--end = char('0' + n % 10);
    n /= 10;
  }
  return end;
}

// n's digits with a '.' before the last `digits` of them (none when digits is 0), at least
// int_digits before it, ending at `end`.
template <typename U>
[[gnu::always_inline]] inline void put_fixed_digits(char* end, U n, int digits, int int_digits) {
  if (digits) {
    end = put_digits_before(end, n, digits);
    *--end = '.';
  }
  put_digits_before(end, n, int_digits);
}

// Decimal digits of n (1 for 0): with log10(2) ~ 1233 / 4096 the bit length gives
// floor(log10(n)) or one more, and one comparison settles it.
inline int decimal_digits(uint64_t n) {
  // clang-format off
  static constexpr uint64_t kPow10[] = {
      1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000, 10000000000,
      100000000000, 1000000000000, 10000000000000, 100000000000000, 1000000000000000,
      10000000000000000, 100000000000000000, 1000000000000000000, 10000000000000000000u};
  // clang-format on
  const int d = (std::bit_width(n | 1) * 1233) >> 12;  // floor(log10(n)), or one more
  return d + 1 - ((n | 1) < kPow10[d] ? 1 : 0);
}

// to_chars_fixed for the values its fast path leaves (and every other): std::to_chars, and the
// '-' of a zero removed when minus_zero is false. Out of line: rare, and large.
[[gnu::noinline]] inline char* to_chars_fixed_exact(char* first, char* last, double v, int digits,
                                                    bool minus_zero) {
  const auto r = std::to_chars(first, last, v, std::chars_format::fixed, digits);
  if (r.ec != std::errc()) return nullptr;
  if (!minus_zero && *first == '-') {  // "-0.000" -> "0.000"
    bool zero = true;
    for (const char* c = first + 1; c < r.ptr; ++c) zero = zero && (*c == '0' || *c == '.');
    if (zero) {
      for (char* c = first; c + 1 < r.ptr; ++c) *c = c[1];
      return r.ptr - 1;
    }
  }
  return r.ptr;
}

}  // namespace fixed_chars_detail

// Writes "%.<digits>f" of v into [first, last) and returns the end, or nullptr when it does not
// fit. minus_zero false: a value that rounds to zero is written without its '-' ("0.000", not
// printf's "-0.000"). Inlined: it is the inner loop of every file of numbers.
[[gnu::always_inline]] inline char* to_chars_fixed(char* first, char* last, double v, int digits,
                                                   bool minus_zero = true) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
  if (digits >= 0 && digits <= 9 && std::isfinite(v)) {
    const double a = std::fabs(v) * kPow10[digits];
    if (a < 4.0e15) {
      const int64_t whole = int64_t(a);       // 0 <= a < 2^52: the truncation is floor(a)
      const double frac = a - double(whole);  // exact
      if (std::fabs(frac - 0.5) > 4.5e-16 * a + 1e-300) {
        // n = the digits of the result without the point; its integer part has at least one.
        const uint64_t n = uint64_t(whole) + (frac > 0.5 ? 1 : 0);
        const int nd = fixed_chars_detail::decimal_digits(n);
        const int int_digits = nd > digits ? nd - digits : 1;
        const bool minus = std::signbit(v) && (minus_zero || n != 0);
        const ptrdiff_t length = ptrdiff_t(minus) + int_digits + (digits ? digits + 1 : 0);
        if (last - first < length) return nullptr;
        char* const end = first + length;
        if (n <= UINT32_MAX)
          fixed_chars_detail::put_fixed_digits(end, uint32_t(n), digits, int_digits);
        else
          fixed_chars_detail::put_fixed_digits(end, n, digits, int_digits);
        if (minus) *first = '-';
        return end;
      }
    }
  }
  return fixed_chars_detail::to_chars_fixed_exact(first, last, v, digits, minus_zero);
}

}  // namespace mimic
