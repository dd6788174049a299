// to_chars_fixed against glibc's printf "%.<digits>f" (the reference: the text the CSV files and
// programs were written with before): random values of every magnitude the files hold, exact
// ties (k / 2^n), values that round to zero from below, and the fallbacks (huge, nan, inf).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "mimic/fixed_chars.hpp"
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

}  // namespace
