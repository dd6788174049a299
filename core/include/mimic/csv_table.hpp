// The CSV dialect of every mimic table (poses, I/O events, calibration grids): one header line
// naming the columns, comma-separated fields, blank lines and lines starting with '#' ignored,
// CRLF accepted. Errors name the file (or `where`) and the line.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mimic::csv {

struct Table {
  std::map<std::string, size_t> col;                           // column name -> field index
  std::vector<std::pair<int, std::vector<std::string>>> rows;  // line number, fields
};

// The whole file as text; throws naming `what` and the file when it cannot be opened.
std::string read_all(const std::filesystem::path& file, const char* what);
// One line split at commas, fields trimmed of spaces and tabs.
std::vector<std::string> split_csv(const std::string& line);
// A finite number from a field; throws "where:line: column 'col': ..." otherwise.
double number(const std::string& s, const std::string& where, int line, const std::string& col);
// Header + rows; throws when a `required` column is missing or a row has too few fields. A
// column `t_s` is also reachable as `t`.
Table parse_table(const std::string& text, const std::string& where,
                  const std::vector<std::string>& required);

}  // namespace mimic::csv
