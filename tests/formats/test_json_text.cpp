// core's JSON string escaper, against RFC 8259 §7 by hand and against Python's json module,
// which must read every escaped string back to the bytes it came from.
#include <gtest/gtest.h>

#include <fstream>
#include <mimic/json_text.hpp>

#include "support/command.hpp"

namespace {

TEST(JsonText, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(mimic::json_string(""), "\"\"");
  EXPECT_EQ(mimic::json_string("lost: few LEDs"), "\"lost: few LEDs\"");
  EXPECT_EQ(mimic::json_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(mimic::json_string("x\ny\t\x1f"), "\"x\\u000ay\\u0009\\u001f\"");
  EXPECT_EQ(mimic::json_string(std::string_view("\0z", 2)), "\"\\u0000z\"");
  EXPECT_EQ(mimic::json_string("\xc2\xb0 und \x7f"), "\"\xc2\xb0 und \x7f\"");  // UTF-8 as is
}

TEST(JsonText, PythonReadsEveryAsciiByteBack) {
  std::string all;
  for (int c = 0; c < 128; ++c) all += static_cast<char>(c);
  const auto dir = mimic_test::temp_dir("json-text");
  const auto file = dir / "s.json";
  std::ofstream(file, std::ios::binary) << mimic::json_string(all);
  const auto r = mimic_test::run_command(
      std::string(MIMIC_REFERENCE_PYTHON) +
      " -c \"import json,sys; s=json.load(open(sys.argv[1])); "
      "print('ok' if s == ''.join(map(chr, range(128))) else 'differs')\" " +
      file.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ok"), std::string::npos) << r.output;
}

}  // namespace
