// Fixed-point text of a double exactly as printf's "%.<digits>f" writes it (correctly rounded,
// ties to even, '.' whatever the locale), fast for the numbers robot programs and CSV files hold:
// where |v| * 10^digits is below 2^52 and not within a few units in the last place of a half, the
// nearest integer of the scaled double is the correctly rounded result (the product is off by at
// most half a unit in the last place), and it is written with integer conversions; every other
// value goes to std::to_chars (the same digits, more slowly).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <system_error>

namespace mimic {

// Writes "%.<digits>f" of v into [first, last) and returns the end, or nullptr when it does not
// fit. minus_zero false: a value that rounds to zero is written without its '-' ("0.000", not
// printf's "-0.000").
inline char* to_chars_fixed(char* first, char* last, double v, int digits, bool minus_zero = true) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
  static constexpr uint64_t kIntPow10[] = {1,      10,      100,      1000,      10000,
                                           100000, 1000000, 10000000, 100000000, 1000000000};
  if (digits >= 0 && digits <= 9 && std::isfinite(v)) {
    const double a = std::fabs(v) * kPow10[digits];
    if (a < 4.0e15) {
      const double whole = std::floor(a);
      const double frac = a - whole;  // exact
      if (std::fabs(frac - 0.5) > 4.5e-16 * a + 1e-300) {
        const uint64_t n = uint64_t(whole) + (frac > 0.5 ? 1 : 0);
        const uint64_t ip = n / kIntPow10[digits], fp = n % kIntPow10[digits];
        char* p = first;
        if (std::signbit(v) && (minus_zero || n != 0)) {
          if (p == last) return nullptr;
          *p++ = '-';
        }
        const auto r = std::to_chars(p, last, ip);
        if (r.ec != std::errc()) return nullptr;
        p = r.ptr;
        if (digits == 0) return p;
        if (last - p < digits + 1) return nullptr;
        *p++ = '.';
        uint64_t f = fp;
        for (int k = digits - 1; k >= 0; --k, f /= 10) p[k] = char('0' + f % 10);
        return p + digits;
      }
    }
  }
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

}  // namespace mimic
