// A cheap pre-scan of structured text files (YAML, JSON, OpenCV XML) before a recursive parser
// sees them: OpenCV's FileStorage and yaml-cpp descend once per nesting level, so 50,000 nested
// `[` overflow the stack. Calibration and marker files are a few kilobytes with a depth below 10.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace mimic {

struct TextLimits {
  size_t max_bytes = 16u << 20;  // 16 MiB
  int max_depth = 64;            // flow brackets, block indentation steps or XML elements
};

// The file's text, read after checking its size; throws "<what> <file>: ..." when it cannot be
// read, is larger than the limit, or nests deeper than the limit (naming the line).
std::string read_limited_text(const std::filesystem::path& file, const std::string& what,
                              const TextLimits& limits = {});

// The depth check alone, on text in memory; returns the 1-based line where the limit is first
// passed, 0 when it is not.
int line_past_depth(const std::string& text, int max_depth);

}  // namespace mimic
