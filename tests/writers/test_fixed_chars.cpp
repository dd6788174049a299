// to_chars_fixed against glibc's printf "%.<digits>f" (the reference: the text the CSV files and
// programs were written with before): random values of every magnitude the files hold, exact
// ties (k / 2^n), values that round to zero from below, and the fallbacks (huge, nan, inf).
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <random>
#include <string>

#include "mimic/fixed_chars.hpp"
#include "mimic/line_buffer.hpp"
#include "mimic/text_format.hpp"

namespace {

std::string printf_fixed(double v, int digits) {
  char b[512];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string fast_fixed(double v, int digits, bool minus_zero = true) {
  char b[512];
  const char* e = mimic::to_chars_fixed(b, b + sizeof b, v, digits, minus_zero);
  return e ? std::string(b, size_t(e - b)) : std::string("(does not fit)");
}

TEST(FixedChars, WritesWhatPrintfWrites) {
  std::mt19937_64 g(20261215);
  std::uniform_real_distribution<double> mm(-3000, 3000), unit(-1, 1);
  size_t bad = 0, n = 0;
  auto check = [&](double v, int digits) {
    ++n;
    const std::string want = printf_fixed(v, digits), got = fast_fixed(v, digits);
    if (want != got && ++bad <= 10)
      ADD_FAILURE() << "%." << digits << "f of " << v << ": printf '" << want << "', got '" << got
                    << "'";
  };
  for (int i = 0; i < 100000; ++i) {
    for (int d : {0, 1, 3, 4, 6, 8}) check(mm(g), d);
    check(unit(g), 8);
    check(unit(g) * 1e-5, 4);  // rounds to (-)0.0000
    check(std::ldexp(unit(g), int(g() % 120) - 60), int(g() % 10));
  }
  for (long k = -50000; k <= 50000; ++k)  // exact ties and near-ties
    for (int d : {0, 1, 2, 3, 4}) {
      check(double(k) / 1024.0, d);
      check(k * 0.5, d);
      check(k * 0.0005, d);
    }
  for (double v : {-0.0, 0.0, -1e-9, 4e15, -4e15, 1e15, 1e300, -1e300, double(NAN),
                   double(INFINITY), -double(INFINITY)})
    for (int d = 0; d <= 12; ++d) check(v, d);
  EXPECT_EQ(bad, 0u) << "of " << n;
}

// Every room from none to one more than printf's text: nullptr exactly when the text does not
// fit, nothing written past the end, and printf's text when it fits.
TEST(FixedChars, FitsExactlyWherePrintfsTextFits) {
  std::mt19937_64 g(20261217);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int i = 0; i < 20000; ++i) {
    const double v = std::ldexp(unit(g), int(g() % 70) - 20);
    const int digits = int(g() % 10);
    const std::string want = printf_fixed(v, digits);
    for (size_t room = 0; room <= want.size() + 1; ++room) {
      char b[600];
      std::fill(b, b + sizeof b, '#');
      const char* e = mimic::to_chars_fixed(b, b + room, v, digits);
      ASSERT_EQ(e != nullptr, room >= want.size()) << v << " %." << digits << "f room " << room;
      if (e) {
        ASSERT_EQ(std::string(b, size_t(e - b)), want);
      }
      ASSERT_EQ(b[room], '#') << "written past the end: " << v << " room " << room;
    }
  }
}

TEST(FixedChars, WithoutMinusZeroAsTheProgramsWriteIt) {
  EXPECT_EQ(fast_fixed(-0.0, 3, false), "0.000");
  EXPECT_EQ(fast_fixed(-0.0004, 3, false), "0.000");
  EXPECT_EQ(fast_fixed(-0.0005, 3, false), "-0.001");  // 0.0005 is a little above in binary
  EXPECT_EQ(fast_fixed(-1e-30, 20, false), "0.00000000000000000000");  // the to_chars path
  EXPECT_EQ(fast_fixed(-12.5, 0, false), "-12");                       // ties to even
  std::string s;
  mimic::append_fixed(s, -0.00001, 4);
  EXPECT_EQ(s, "0.0000");
  EXPECT_THROW(mimic::append_fixed(s, std::nan(""), 3), std::runtime_error);
}

// LineBuffer against printf: lines of random numbers, separators and texts of every length (also
// longer than the buffer), each built with snprintf as the reference.
std::string printf_no_minus_zero(double v, int digits) {
  std::string s = printf_fixed(v, digits);
  if (s[0] == '-' && s.find_first_not_of("0.", 1) == std::string::npos) s.erase(0, 1);
  return s;
}

TEST(LineBuffer, LinesAreWhatPrintfWrites) {
  std::mt19937_64 g(20261216);
  std::uniform_real_distribution<double> mm(-3000, 3000), unit(-1, 1);
  const double specials[] = {
      double(NAN), double(INFINITY), -double(INFINITY), 1e300, -1e300, -0.0, -1e-9, 4e15, -4e15};
  std::string got, want;
  mimic::LineBuffer line(got);
  for (int row = 0; row < 20000; ++row) {
    const int items = int(g() % 40);  // up to ~600 characters: lines longer than the buffer
    for (int i = 0; i < items; ++i) {
      const int digits = int(g() % 10);
      switch (g() % 7) {
        case 0: {
          const double v = mm(g);
          line.fixed(v, digits);
          want += printf_no_minus_zero(v, digits);
          break;
        }
        case 1: {
          const double v = unit(g) * std::pow(10.0, double(g() % 30) - 15);
          line.printf_fixed(v, digits);
          want += printf_fixed(v, digits);
          break;
        }
        case 2: {
          const double v = specials[g() % std::size(specials)];
          line.printf_fixed(v, digits);
          want += printf_fixed(v, digits);
          break;
        }
        case 3: {
          const long long v = (long long)g() >> (g() % 64);
          line.integer(v);
          char b[32];
          std::snprintf(b, sizeof b, "%lld", v);
          want += b;
          break;
        }
        case 5: {  // right-aligned, as the Fanuc /POS values
          const double v = mm(g) * std::pow(10.0, -double(g() % 8));
          const size_t width = g() % 16;
          line.fixed(v, digits, width);
          const std::string s = printf_no_minus_zero(v, digits);
          want += std::string(width > s.size() ? width - s.size() : 0, ' ') + s;
          break;
        }
        case 4: {
          const std::string text(g() % 300, char('a' + g() % 26));
          line.put(text);
          want += text;
          break;
        }
        default:
          line.put(',');
          want += ',';
      }
    }
    line.put("\r\n");
    want += "\r\n";
    line.flush();
    ASSERT_EQ(got.size(), want.size()) << "row " << row;
  }
  EXPECT_TRUE(got == want);
  // The extremes of a long long, and printf's text of huge values (longer than a number's room).
  got.clear();
  line.integer(LLONG_MIN).put(' ').integer(LLONG_MAX).put(' ').printf_fixed(-1e300, 4);
  line.flush();
  EXPECT_EQ(got, "-9223372036854775808 9223372036854775807 " + printf_fixed(-1e300, 4));
}

TEST(LineBuffer, TextReachesTheStringAtFlushOnly) {
  std::string out = "head;";
  mimic::LineBuffer line(out);
  line.put("C00001=").fixed(-0.0001, 3).put(',').fixed(12.5, 0);
  EXPECT_EQ(out, "head;");
  line.flush();
  EXPECT_EQ(out, "head;C00001=0.000,12");  // no "-0.000"; ties to even as printf
  line.flush();
  EXPECT_EQ(out, "head;C00001=0.000,12");
}

TEST(LineBuffer, FixedRefusesWhatAppendFixedRefuses) {
  std::string out;
  mimic::LineBuffer line(out);
  for (double v : {double(NAN), double(INFINITY), -double(INFINITY)}) {
    try {
      line.fixed(v, 3);
      ADD_FAILURE() << v << " was written";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "a non-finite number cannot be written");
    }
  }
  // 1e70 with 3 digits is 75 characters, beyond a number's room (64): refused.
  EXPECT_THROW(line.fixed(1e70, 3), std::runtime_error);
  line.fixed(1e50, 3);  // 55 characters fit
  line.flush();
  EXPECT_EQ(out, printf_fixed(1e50, 3));
}

}  // namespace
