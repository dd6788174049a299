#include "mimic/params.hpp"

#include <sstream>
#include <stdexcept>

namespace mimic {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::boolean:
      return "boolean";
    case ParamType::integer:
      return "integer";
    case ParamType::real:
      return "real number";
    case ParamType::string:
      return "string";
    case ParamType::path:
      return "path";
    case ParamType::choice:
      return "choice";
    case ParamType::string_list:
      return "list of strings";
    case ParamType::path_list:
      return "list of paths";
    case ParamType::real_list:
      return "list of real numbers";
    case ParamType::resource:
      return "resource name";
  }
  return "?";
}

bool Params::has(const std::string& name) const {
  auto it = values_.find(name);
  return it != values_.end() && !std::holds_alternative<std::monostate>(it->second);
}

const ParamValue& Params::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() || std::holds_alternative<std::monostate>(it->second))
    throw std::logic_error("parameter '" + name + "' is not declared or not set");
  return it->second;
}

template <typename T>
static const T& as(const ParamValue& v, const std::string& name, const char* what) {
  if (auto* p = std::get_if<T>(&v)) return *p;
  throw std::logic_error("parameter '" + name + "' read as " + what + " but holds " +
                         format_value(v));
}

bool Params::boolean(const std::string& n) const { return as<bool>(at(n), n, "boolean"); }
int64_t Params::integer(const std::string& n) const { return as<int64_t>(at(n), n, "integer"); }
double Params::real(const std::string& n) const { return as<double>(at(n), n, "real"); }
const std::string& Params::string(const std::string& n) const {
  return as<std::string>(at(n), n, "string");
}
const std::vector<std::string>& Params::strings(const std::string& n) const {
  return as<std::vector<std::string>>(at(n), n, "list of strings");
}
const std::vector<double>& Params::reals(const std::string& n) const {
  return as<std::vector<double>>(at(n), n, "list of reals");
}

std::string format_value(const ParamValue& v) {
  std::ostringstream os;
  os.precision(10);
  struct Visitor {
    std::ostringstream& os;
    void operator()(std::monostate) { os << "(unset)"; }
    void operator()(bool b) { os << (b ? "true" : "false"); }
    void operator()(int64_t i) { os << i; }
    void operator()(double d) { os << d; }
    void operator()(const std::string& s) { os << s; }
    void operator()(const std::vector<std::string>& l) {
      os << '[';
      for (size_t i = 0; i < l.size(); ++i) os << (i ? ", " : "") << l[i];
      os << ']';
    }
    void operator()(const std::vector<double>& l) {
      os << '[';
      for (size_t i = 0; i < l.size(); ++i) os << (i ? ", " : "") << l[i];
      os << ']';
    }
  };
  std::visit(Visitor{os}, v);
  return os.str();
}

}  // namespace mimic
