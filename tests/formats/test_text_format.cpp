// strformat, fixed and join against the standard library's own formatting (iostreams), including
// texts far longer than any fixed buffer.
#include <gtest/gtest.h>

#include <iomanip>
#include <mimic/text_format.hpp>
#include <sstream>

namespace {

TEST(TextFormat, StrformatMatchesIostreams) {
  std::ostringstream want;
  want << "frame " << 42 << " (t = " << std::fixed << std::setprecision(3) << 1.68 << " s)";
  EXPECT_EQ(mimic::strformat("frame %lld (t = %.3f s)", 42LL, 1.68), want.str());
}

TEST(TextFormat, StrformatNeverTruncates) {
  for (size_t n : {0u, 1u, 255u, 511u, 512u, 513u, 4096u, 100000u}) {
    const std::string word(n, 'x');
    const std::string text = mimic::strformat("<%s|%d>", word.c_str(), 7);
    ASSERT_EQ(text.size(), n + 4) << n;
    EXPECT_EQ(text, "<" + word + "|7>") << n;
  }
}

TEST(TextFormat, EmptyFormatGivesEmptyString) { EXPECT_EQ(mimic::strformat("%s", ""), ""); }

TEST(TextFormat, FixedRoundsLikeIostreams) {
  for (double v : {0.0, -0.04, 12.345, 99.95, 1e9 + 0.5, -123.456789}) {
    for (int digits : {0, 1, 4}) {
      std::ostringstream want;
      want << std::fixed << std::setprecision(digits) << v;
      EXPECT_EQ(mimic::fixed(v, digits), want.str()) << v << " " << digits;
    }
  }
}

TEST(TextFormat, JoinPutsTheSeparatorBetweenItemsOnly) {
  EXPECT_EQ(mimic::join({}), "");
  EXPECT_EQ(mimic::join({"a"}), "a");
  EXPECT_EQ(mimic::join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(mimic::join({"a", "", "c"}, " | "), "a |  | c");
  EXPECT_EQ(mimic::join({"x", "y"}, ""), "xy");
}

}  // namespace
