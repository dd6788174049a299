#include "text_limits.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mimic {

namespace {

// Depth of one line's block structure: its indentation plus the `- ` sequence markers that open
// a nested sequence on the same line (`- - - x`). Both count one level per character pair at most,
// so the measure bounds the parser's recursion from above.
int block_depth(const std::string& text, size_t begin, size_t end) {
  int depth = 0;
  size_t i = begin;
  while (i < end && (text[i] == ' ' || text[i] == '-' || text[i] == '\t')) {
    if (text[i] == '-') ++depth;
    ++i;
  }
  return depth + int((i - begin) / 2);
}

// True when position i starts a token: the previous non-blank character on the line is an
// indicator (`[{,:-`) or there is none.
bool token_start(const std::string& text, size_t line_start, size_t i) {
  size_t j = i;
  while (j > line_start && (text[j - 1] == ' ' || text[j - 1] == '\t')) --j;
  if (j == line_start) return true;
  const char p = text[j - 1];
  return p == '[' || p == '{' || p == ',' || p == ':' || p == '-';
}

}  // namespace

int line_past_depth(const std::string& text, int max_depth) {
  const bool xml = text.find_first_not_of(" \t\r\n") != std::string::npos &&
                   text[text.find_first_not_of(" \t\r\n")] == '<';
  int flow = 0, line = 1;
  char quote = 0;
  bool comment = false;
  size_t line_start = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      line_start = i + 1;
      if (!xml && quote == 0 && flow == 0) {
        size_t end = text.find('\n', line_start);
        if (block_depth(text, line_start, end == std::string::npos ? text.size() : end) > max_depth)
          return line;
      }
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"')
        ++i;
      else if (c == quote)
        quote = 0;
      continue;
    }
    if (xml) {
      if (c == '<' && i + 1 < text.size()) {
        const char n = text[i + 1];
        if (n == '/')
          flow = std::max(0, flow - 1);
        else if (n != '?' && n != '!')
          ++flow;
      } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '>') {
        flow = std::max(0, flow - 1);
      }
    } else if (c == '#' && (i == line_start || text[i - 1] == ' ' || text[i - 1] == '\t')) {
      comment = true;
    } else if ((c == '"' || c == '\'') && token_start(text, line_start, i)) {
      quote = c;  // a quoted scalar begins only where a token begins (YAML 1.2 §7.3)
    } else if (c == '[' || c == '{') {
      ++flow;
    } else if ((c == ']' || c == '}') && flow > 0) {
      --flow;
    }
    if (flow > max_depth) return line;
  }
  if (!xml && block_depth(text, 0, std::min(text.size(), text.find('\n'))) > max_depth) return 1;
  return 0;
}

std::string read_limited_text(const std::filesystem::path& file, const std::string& what,
                              const TextLimits& limits) {
  const std::string where = what + " " + file.string();
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0)
    throw std::runtime_error(
        where + ": " + (errno == ENOENT ? std::string("file not found") : std::strerror(errno)));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error(where + ": not a regular file");
  if (uint64_t(st.st_size) > limits.max_bytes)
    throw std::runtime_error(where + ": " + std::to_string(st.st_size) +
                             " bytes, more than the limit of " + std::to_string(limits.max_bytes) +
                             " for this kind of file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(where + ": cannot be read (" + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (text.size() > limits.max_bytes)
    throw std::runtime_error(where + ": more than " + std::to_string(limits.max_bytes) + " bytes");
  if (int line = line_past_depth(text, limits.max_depth))
    throw std::runtime_error(where + ":" + std::to_string(line) + ": nested deeper than " +
                             std::to_string(limits.max_depth) + " levels");
  return text;
}

}  // namespace mimic
