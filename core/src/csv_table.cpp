#include "mimic/csv_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mimic::csv {

std::string read_all(const std::filesystem::path& file, const char* what) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw std::runtime_error(std::string("cannot open the ") + what + " '" + file.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  f.push_back(cur);
  for (auto& s : f) {  // trim spaces
    size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    s = a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  }
  return f;
}

double number(const std::string& s, const std::string& where, int line, const std::string& col) {
  double v = 0;
  const char* b = s.data();
  const char* e = b + s.size();
  auto r = std::from_chars(b, e, v);
  if (s.empty() || r.ec != std::errc() || r.ptr != e)
    throw std::runtime_error(where + ":" + std::to_string(line) + ": column '" + col + "': '" + s +
                             "' is not a number");
  if (!std::isfinite(v))
    throw std::runtime_error(where + ":" + std::to_string(line) + ": column '" + col + "' is " + s +
                             " (not finite)");
  return v;
}


Table parse_table(const std::string& text, const std::string& where,
                  const std::vector<std::string>& required) {
  Table t;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    auto f = split_csv(line);
    if (!header) {
      for (size_t i = 0; i < f.size(); ++i) t.col[f[i]] = i;
      if (t.col.count("t_s") && !t.col.count("t")) t.col["t"] = t.col["t_s"];
      for (const auto& r : required)
        if (!t.col.count(r))
          throw std::runtime_error(where + ":" + std::to_string(n) +
                                   ": the header has no column '" + r + "' (expected " +
                                   [&] {
                                     std::string s;
                                     for (const auto& x : required) s += (s.empty() ? "" : ",") + x;
                                     return s;
                                   }() +
                                   ")");
      header = true;
      continue;
    }
    if (f.size() < t.col.size())
      throw std::runtime_error(where + ":" + std::to_string(n) + ": " + std::to_string(f.size()) +
                               " fields, the header has " + std::to_string(t.col.size()));
    t.rows.emplace_back(n, std::move(f));
  }
  if (!header) throw std::runtime_error(where + ": empty file (no header line)");
  return t;
}

}  // namespace mimic::csv
