#include "mimic/spec.hpp"

namespace mimic {

ParamRef ParamListSpec::add(ParamSpec p) {
  params_.push_back(std::move(p));
  return ParamRef(params_.back());
}

static ParamSpec make(std::string name, ParamType type, ParamValue def) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = type;
  p.default_value = std::move(def);
  return p;
}

ParamRef ParamListSpec::boolean(std::string n, bool d) {
  return add(make(std::move(n), ParamType::boolean, d));
}
ParamRef ParamListSpec::integer(std::string n, int64_t d) {
  return add(make(std::move(n), ParamType::integer, d));
}
ParamRef ParamListSpec::real(std::string n, double d) {
  return add(make(std::move(n), ParamType::real, d));
}
ParamRef ParamListSpec::string(std::string n, std::string d) {
  return add(make(std::move(n), ParamType::string, std::move(d)));
}
ParamRef ParamListSpec::path(std::string n, std::string d) {
  return add(make(std::move(n), ParamType::path, std::move(d)));
}
ParamRef ParamListSpec::choice(std::string n, std::string d, std::vector<std::string> choices) {
  ParamSpec p = make(std::move(n), ParamType::choice, std::move(d));
  p.choices = std::move(choices);
  return add(std::move(p));
}
ParamRef ParamListSpec::strings(std::string n, std::vector<std::string> d) {
  return add(make(std::move(n), ParamType::string_list, std::move(d)));
}
ParamRef ParamListSpec::paths(std::string n, std::vector<std::string> d) {
  return add(make(std::move(n), ParamType::path_list, std::move(d)));
}
ParamRef ParamListSpec::reals(std::string n, std::vector<double> d) {
  return add(make(std::move(n), ParamType::real_list, std::move(d)));
}
ParamRef ParamListSpec::required(std::string n, ParamType type) {
  ParamSpec p = make(std::move(n), type, std::monostate{});
  p.required = true;
  return add(std::move(p));
}
ParamRef ParamListSpec::optional(std::string n, ParamType type) {
  return add(make(std::move(n), type, std::monostate{}));
}
ParamRef ParamListSpec::resource(std::string n, std::string kind) {
  ParamSpec p = make(n, ParamType::resource, n);
  p.resource_kind = std::move(kind);
  return add(std::move(p));
}

ParamRef ParamListSpec::optional_resource(std::string n, std::string kind) {
  ParamSpec p = make(std::move(n), ParamType::resource, std::monostate{});
  p.resource_kind = std::move(kind);
  return add(std::move(p));
}

const ParamSpec* ParamListSpec::find_param(const std::string& name) const {
  for (const auto& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}

static int index_of(const std::vector<PortSpec>& ports, const std::string& name) {
  for (size_t i = 0; i < ports.size(); ++i)
    if (ports[i].name == name) return static_cast<int>(i);
  return -1;
}
int StageSpec::input_index(const std::string& port) const { return index_of(inputs_, port); }
int StageSpec::output_index(const std::string& port) const { return index_of(outputs_, port); }

}  // namespace mimic
