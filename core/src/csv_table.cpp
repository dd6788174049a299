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

namespace {

std::string at(const std::string& where, int line) { return where + ":" + std::to_string(line); }

// Column name -> index; refuses a repeated name, naming both positions (1-based).
std::map<std::string, size_t> header_columns(const std::vector<std::string>& f,
                                             const std::string& where, int line) {
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < f.size(); ++i) {
    if (f[i].empty()) continue;
    auto [it, fresh] = col.emplace(f[i], i);
    if (!fresh)
      throw std::runtime_error(at(where, line) + ": column '" + f[i] +
                               "' is named twice (columns " + std::to_string(it->second + 1) +
                               " and " + std::to_string(i + 1) + ")");
  }
  if (col.count("t_s") && !col.count("t")) col["t"] = col["t_s"];
  return col;
}

void check_required(const std::map<std::string, size_t>& col,
                    const std::vector<std::string>& required, const std::string& where, int line) {
  for (const auto& r : required) {
    if (col.count(r)) continue;
    std::string all;
    for (const auto& x : required) all += (all.empty() ? "" : ",") + x;
    throw std::runtime_error(at(where, line) + ": the header has no column '" + r + "' (expected " +
                             all + ")");
  }
}

}  // namespace

std::ifstream open_input(const std::filesystem::path& file, const char* what) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw std::runtime_error(std::string("cannot open the ") + what + " '" + file.string() + "'");
  return in;
}

void for_each_row(std::istream& in, const std::string& where,
                  const std::vector<std::string>& required, const RowFn& row,
                  const HeaderFn& on_header) {
  std::map<std::string, size_t> col;
  size_t width = 0;
  std::string line;
  int n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    auto f = split_csv(line);
    if (!header) {
      col = header_columns(f, where, n);
      check_required(col, required, where, n);
      width = f.size();
      header = true;
      if (on_header) on_header(col);
      continue;
    }
    // Extra trailing fields are accepted only when empty (trailing commas).
    while (f.size() > width && f.back().empty()) f.pop_back();
    if (f.size() != width)
      throw std::runtime_error(at(where, n) + ": " + std::to_string(f.size()) +
                               " fields, the header has " + std::to_string(width));
    row(col, n, f);
  }
  if (in.bad()) throw std::runtime_error(where + ": read error");
  if (!header) throw std::runtime_error(where + ": empty file (no header line)");
}

Table parse_table(const std::string& text, const std::string& where,
                  const std::vector<std::string>& required) {
  Table t;
  std::istringstream in(text);
  for_each_row(
      in, where, required,
      [&](const std::map<std::string, size_t>&, int line, const std::vector<std::string>& f) {
        t.rows.emplace_back(line, f);
      },
      [&](const std::map<std::string, size_t>& col) { t.col = col; });
  return t;
}

}  // namespace mimic::csv
