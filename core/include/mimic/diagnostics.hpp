// Compiler-style messages: "demo.yaml:14:17: error: ...", all of a file's errors at once.
#pragma once

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mimic {

struct SourceLoc {
  std::string file;  // pipeline file, or "<command line>" for --set
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;
  std::string str() const;  // "file:line:column"
};

struct Diagnostic {
  SourceLoc loc;
  std::string message;
  std::vector<std::string> notes;
};

class Diagnostics {
 public:
  Diagnostic& error(SourceLoc loc, std::string message);
  bool ok() const { return errors_.empty(); }
  const std::vector<Diagnostic>& errors() const { return errors_; }
  // Reading order: the file's errors by position, then the command line's.
  void sort();
  void print(std::ostream& os) const;
  std::string str() const;

 private:
  std::vector<Diagnostic> errors_;
};

// Thrown where a single diagnostic must stop the caller (the stage harness, resource loading).
class ValidationError : public std::runtime_error {
 public:
  explicit ValidationError(const Diagnostics& d) : std::runtime_error(d.str()), diagnostics(d) {}
  Diagnostics diagnostics;
};

}  // namespace mimic
