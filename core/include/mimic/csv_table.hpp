// The CSV dialect of every mimic table (poses, I/O events, calibration grids): one header line
// naming the columns, comma-separated fields, blank lines and lines starting with '#' ignored,
// CRLF and a UTF-8 byte order mark accepted. Column names are unique (a name given twice is an
// error naming both positions); every row has as many fields as the header, except that extra
// trailing fields that are all empty are accepted (spreadsheets export them as trailing commas).
// Errors name the file (or `where`) and the line.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <istream>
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
// Header + rows; throws when a `required` column is missing, a name repeats or a row has another
// number of fields than the header. A column `t_s` is also reachable as `t`.
Table parse_table(const std::string& text, const std::string& where,
                  const std::vector<std::string>& required);

// The same dialect read line by line, so that memory follows what `row` keeps, not the text:
// `row(columns, line, fields)` is called for each data row, with `fields.size()` equal to the
// header's field count.
using RowFn = std::function<void(const std::map<std::string, size_t>& columns, int line,
                                 const std::vector<std::string>& fields)>;
using HeaderFn = std::function<void(const std::map<std::string, size_t>& columns)>;
void for_each_row(std::istream& in, const std::string& where,
                  const std::vector<std::string>& required, const RowFn& row,
                  const HeaderFn& on_header = {});
// A file opened for for_each_row; throws naming `what` and the file when it cannot be opened.
std::ifstream open_input(const std::filesystem::path& file, const char* what);

}  // namespace mimic::csv
