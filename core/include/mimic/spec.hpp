// The one place where a stage kind (or a shared resource kind) says what it is: name, one line of
// documentation, ports with their packet types, parameters with type, default, unit, range or
// choices. Validation, `mimic describe` and error messages all read this declaration.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mimic/packet.hpp"
#include "mimic/params.hpp"

namespace mimic {

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  ParamValue default_value;          // monostate: no default
  bool required = false;             // no default, must be given
  std::string unit;                  // "mm", "s", "px", "deg", "mm/s", ...
  std::optional<double> min, max;    // inclusive, for integer, real and real_list
  std::vector<std::string> choices;  // for choice
  std::string resource_kind;         // for resource
  std::string doc;
};

// The handle returned by the declaration helpers, for fluent refinements:
//   spec.real("radius_mm", 50).unit("mm").range(1, 1000).doc("marker sphere radius");
class ParamRef {
 public:
  explicit ParamRef(ParamSpec& p) : p_(&p) {}
  ParamRef& unit(std::string u) {
    p_->unit = std::move(u);
    return *this;
  }
  ParamRef& range(double lo, double hi) {
    p_->min = lo;
    p_->max = hi;
    return *this;
  }
  ParamRef& at_least(double lo) {
    p_->min = lo;
    return *this;
  }
  ParamRef& doc(std::string d) {
    p_->doc = std::move(d);
    return *this;
  }

 private:
  ParamSpec* p_;
};

struct PortSpec {
  std::string name;
  std::string type;  // PacketTraits<T>::name
  std::string doc;
  bool optional = false;  // an input that may stay unconnected
};

class ParamListSpec {
 public:
  ParamRef boolean(std::string name, bool def);
  ParamRef integer(std::string name, int64_t def);
  ParamRef real(std::string name, double def);
  ParamRef string(std::string name, std::string def);
  ParamRef path(std::string name, std::string def);
  ParamRef choice(std::string name, std::string def, std::vector<std::string> choices);
  ParamRef strings(std::string name, std::vector<std::string> def);
  ParamRef paths(std::string name, std::vector<std::string> def);
  ParamRef reals(std::string name, std::vector<double> def);
  // A parameter that must be given (no default), or that may stay unset (`optional`).
  ParamRef required(std::string name, ParamType type);
  ParamRef optional(std::string name, ParamType type);
  // A reference to a shared resource; the default is the resource named like the parameter.
  ParamRef resource(std::string name, std::string kind);

  const std::vector<ParamSpec>& params() const { return params_; }
  const ParamSpec* find_param(const std::string& name) const;

 private:
  ParamRef add(ParamSpec p);
  std::vector<ParamSpec> params_;
};

enum class StageRole : uint8_t {
  source,  // no inputs; produces packets on its own thread
  stage    // consumes inputs (streaming and/or at end of stream)
};

class StageSpec : public ParamListSpec {
 public:
  StageSpec& name(std::string n) {
    name_ = std::move(n);
    return *this;
  }
  StageSpec& doc(std::string d) {
    doc_ = std::move(d);
    return *this;
  }

  template <typename T>
  StageSpec& input(std::string port, std::string doc = {}) {
    inputs_.push_back({std::move(port), std::string(PacketTraits<T>::name), std::move(doc)});
    return *this;
  }
  template <typename T>
  StageSpec& optional_input(std::string port, std::string doc = {}) {
    inputs_.push_back({std::move(port), std::string(PacketTraits<T>::name), std::move(doc), true});
    return *this;
  }
  template <typename T>
  StageSpec& output(std::string port, std::string doc = {}) {
    outputs_.push_back({std::move(port), std::string(PacketTraits<T>::name), std::move(doc)});
    return *this;
  }

  const std::string& name() const { return name_; }
  const std::string& doc() const { return doc_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  int input_index(const std::string& port) const;   // -1 when absent
  int output_index(const std::string& port) const;  // -1 when absent
  StageRole role = StageRole::stage;

 private:
  std::string name_, doc_;
  std::vector<PortSpec> inputs_, outputs_;
};

class ResourceSpec : public ParamListSpec {
 public:
  ResourceSpec& kind(std::string k) {
    kind_ = std::move(k);
    return *this;
  }
  ResourceSpec& doc(std::string d) {
    doc_ = std::move(d);
    return *this;
  }
  const std::string& kind() const { return kind_; }
  const std::string& doc() const { return doc_; }

 private:
  std::string kind_, doc_;
};

}  // namespace mimic
