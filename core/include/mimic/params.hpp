// Parameter values after validation. Stages read them by name; the types were checked against the
// stage's declaration before the stage was built, so a wrong-type read is a plugin bug.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace mimic {

enum class ParamType : uint8_t {
  boolean,
  integer,
  real,  // an integer in YAML is accepted and converted exactly
  string,
  path,         // resolved to an absolute path (file paths: the pipeline's folder; --set: the cwd)
  choice,       // one of a declared list of words
  string_list,  // a YAML list, or one comma-separated string from --set
  path_list,    // as string_list, every element resolved like `path`
  real_list,
  resource  // the name of a shared resource of a declared kind
};
const char* to_string(ParamType t);

using ParamValue = std::variant<std::monostate, bool, int64_t, double, std::string,
                                std::vector<std::string>, std::vector<double>>;

class Params {
 public:
  bool has(const std::string& name) const;  // false for an optional parameter left unset
  bool boolean(const std::string& name) const;
  int64_t integer(const std::string& name) const;
  double real(const std::string& name) const;
  const std::string& string(const std::string& name) const;  // also path, choice and resource
  const std::vector<std::string>& strings(const std::string& name) const;
  const std::vector<double>& reals(const std::string& name) const;

  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  const ParamValue& at(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

std::string format_value(const ParamValue& v);

}  // namespace mimic
