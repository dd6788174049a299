#include "mimic/diagnostics.hpp"

#include <algorithm>
#include <sstream>
#include <tuple>

namespace mimic {

std::string SourceLoc::str() const {
  std::string s = file.empty() ? "<input>" : file;
  if (line > 0) {
    // Appended piece by piece: `":" + std::to_string()` trips GCC 12's false -Wrestrict (105651).
    s += ':';
    s += std::to_string(line);
    s += ':';
    s += std::to_string(column);
  }
  return s;
}

Diagnostic& Diagnostics::error(SourceLoc loc, std::string message) {
  errors_.push_back({std::move(loc), std::move(message), {}});
  return errors_.back();
}

void Diagnostics::sort() {
  std::stable_sort(errors_.begin(), errors_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    bool a_cli = a.loc.line == 0, b_cli = b.loc.line == 0;
    if (a_cli != b_cli) return b_cli;
    return std::tie(a.loc.line, a.loc.column) < std::tie(b.loc.line, b.loc.column);
  });
}

void Diagnostics::print(std::ostream& os) const {
  for (const auto& d : errors_) {
    os << d.loc.str() << ": error: " << d.message << '\n';
    for (const auto& n : d.notes) os << d.loc.str() << ": note: " << n << '\n';
  }
  if (errors_.size() > 1) os << errors_.size() << " errors\n";
}

std::string Diagnostics::str() const {
  std::ostringstream os;
  print(os);
  return os.str();
}

}  // namespace mimic
