// The one place where a stage kind (or a shared resource kind) says what it is: name, one line of
// documentation, ports with their packet types, parameters with type, default, unit, range or
// choices. Validation, `mimic describe` and error messages all read this declaration.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeindex>
#include <utility>
#include <variant>
#include <vector>

#include "mimic/packet.hpp"
#include "mimic/params.hpp"
#include "mimic/resource_kind.hpp"

namespace mimic {

// What a run does with a path parameter: reads it (resolved against the pipeline's folder, like
// every input), or writes it (resolved against the current folder, and checked for writability
// at validation, so that `validate` refuses what the run could not write).
enum class PathUse : uint8_t { input, output_file, output_folder };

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
  PathUse path_use = PathUse::input;  // for path and path_list
  bool non_empty = false;             // string and list types: an empty value is refused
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
  // A path the run writes: a file, or a folder it creates (see PathUse).
  ParamRef& output() {
    p_->path_use = PathUse::output_file;
    return *this;
  }
  ParamRef& output_folder() {
    p_->path_use = PathUse::output_folder;
    return *this;
  }
  // An empty string or list is refused at validation, not left to the stage at run start.
  ParamRef& non_empty() {
    p_->non_empty = true;
    return *this;
  }
  // No default: the pipeline must give it.
  ParamRef& required() {
    p_->required = true;
    p_->default_value = std::monostate{};
    return *this;
  }

 private:
  ParamSpec* p_;
};

// How a validated parameter reaches a member of a stage's options struct. The binding is the only
// place that names the parameter; the struct's member initialiser is the only default.
struct ParamBinding {
  std::string name;
  std::type_index options_type = typeid(void);
  std::function<void(void* options, const Params& params)> assign;
};

namespace detail {
template <typename T>
struct is_optional : std::false_type {
  using value_type = T;
};
template <typename T>
struct is_optional<std::optional<T>> : std::true_type {
  using value_type = T;
};

// The parameter type a C++ member type maps to; `path` and `choice` are asked for explicitly.
template <typename M>
constexpr ParamType param_type_of() {
  if constexpr (std::is_same_v<M, bool>)
    return ParamType::boolean;
  else if constexpr (std::is_integral_v<M>)
    return ParamType::integer;
  else if constexpr (std::is_floating_point_v<M>)
    return ParamType::real;
  else if constexpr (std::is_same_v<M, std::string>)
    return ParamType::string;
  else if constexpr (std::is_same_v<M, std::vector<std::string>>)
    return ParamType::string_list;
  else if constexpr (std::is_same_v<M, std::vector<double>>)
    return ParamType::real_list;
  else
    static_assert(sizeof(M) == 0, "mimic: no parameter type for this member type");
}

template <typename M>
ParamValue to_param_value(const M& v) {
  if constexpr (std::is_same_v<M, bool>)
    return v;
  else if constexpr (std::is_integral_v<M>)
    return static_cast<int64_t>(v);
  else if constexpr (std::is_floating_point_v<M>)
    return static_cast<double>(v);
  else
    return v;
}

template <typename M>
M from_params(const Params& params, const std::string& name) {
  if constexpr (std::is_same_v<M, bool>)
    return params.boolean(name);
  else if constexpr (std::is_integral_v<M>)
    return static_cast<M>(params.integer(name));
  else if constexpr (std::is_floating_point_v<M>)
    return static_cast<M>(params.real(name));
  else if constexpr (std::is_same_v<M, std::string>)
    return params.string(name);
  else if constexpr (std::is_same_v<M, std::vector<std::string>>)
    return params.strings(name);
  else
    return params.reals(name);
}
}  // namespace detail

struct PortSpec {
  std::string name;
  std::string type;  // PacketTraits<T>::name
  std::string doc;
  bool optional = false;   // an input that may stay unconnected
  bool droppable = false;  // PacketTraits: a live source's edge may drop it under load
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
  // A reference to a shared resource; the default is the resource named like the parameter. By
  // type, the kind comes from ResourceTraits<T>: s.resource<RigCalibration>("rig").
  ParamRef resource(std::string name, std::string kind);
  template <typename T>
  ParamRef resource(std::string name) {
    return resource(std::move(name), std::string(ResourceTraits<T>::kind));
  }
  // A resource reference that may stay unset (no default); the stage reads it with
  // ctx.optional_resource<T>(name), null when the pipeline names none.
  ParamRef optional_resource(std::string name, std::string kind);
  template <typename T>
  ParamRef optional_resource(std::string name) {
    return optional_resource(std::move(name), std::string(ResourceTraits<T>::kind));
  }

  // A parameter bound to a member of the options struct O: the type and the default come from the
  // member (its initialiser in O{}), the binding adds unit, range and doc:
  //   s.bind("radius_tol_mm", &PoseConfig::radius_tol_mm).unit("mm").range(0.01, 100).doc(...);
  // A std::optional member is an optional parameter. The stage receives the filled struct.
  template <typename O, typename M>
  ParamRef bind(std::string name, M O::*member) {
    return bind_as<O, M>(std::move(name), field(member), ParamType::real, /*explicit_type=*/false);
  }
  // A member of a nested options struct, so that a group of options shared with an algorithm
  // (ThesisOptions inside PoseConfig) is declared once:
  //   s.bind("min_leds", &PoseConfig::thesis, &ThesisOptions::min_leds).range(4, 1000);
  template <typename O, typename N, typename M>
  ParamRef bind(std::string name, N O::*outer, M N::*member) {
    return bind_as<O, M>(std::move(name), field(outer, member), ParamType::real, false);
  }
  // The same for a string member that holds a path (resolved like `path`) or one of `choices`;
  // a std::optional<std::string> member is an optional path.
  template <typename O, typename M>
  ParamRef bind_path(std::string name, M O::*member) {
    static_assert(std::is_same_v<typename detail::is_optional<M>::value_type, std::string>,
                  "mimic: bind_path binds a std::string or std::optional<std::string> member");
    return bind_as<O, M>(std::move(name), field(member), ParamType::path, true);
  }
  template <typename O>
  ParamRef bind_paths(std::string name, std::vector<std::string> O::*member) {
    return bind_as<O, std::vector<std::string>>(std::move(name), field(member),
                                                ParamType::path_list, true);
  }
  template <typename O>
  ParamRef bind_choice(std::string name, std::string O::*member, std::vector<std::string> choices) {
    ParamRef r = bind_as<O, std::string>(std::move(name), field(member), ParamType::choice, true);
    params_.back().choices = std::move(choices);
    return r;
  }

  // An enum member set from one of `choices`, each a word and the value it stands for; the
  // default is the word of the member's initialiser in O{}:
  //   s.bind_choice("mode", &SegmentOptions::mode, {{"free_hand", SegmentMode::free_hand}, ...});
  template <typename O, typename E>
  requires std::is_enum_v<E> ParamRef bind_choice(std::string name, E O::*member,
                                                  std::vector<std::pair<std::string, E>> choices) {
    ParamSpec p;
    p.name = name;
    p.type = ParamType::choice;
    const E def = O{}.*member;
    for (const auto& [word, value] : choices) {
      p.choices.push_back(word);
      if (value == def && std::holds_alternative<std::monostate>(p.default_value))
        p.default_value = word;
    }
    if (std::holds_alternative<std::monostate>(p.default_value))
      throw std::logic_error("parameter '" + name + "': the member's default is not a choice");
    ParamBinding b;
    b.name = name;
    b.options_type = typeid(O);
    b.assign = [member, name, choices = std::move(choices)](void* options, const Params& params) {
      const std::string word = params.string(name);
      for (const auto& [w, value] : choices) {
        if (w != word) continue;
        static_cast<O*>(options)->*member = value;
        return;
      }
      throw std::logic_error("parameter '" + name + "': '" + word + "' is not one of its choices");
    };
    bindings_.push_back(std::move(b));
    return add(std::move(p));
  }

  const std::vector<ParamSpec>& params() const { return params_; }
  // A parameter declared in full, as read back from a plugin scan's report.
  ParamRef add_declared(ParamSpec p) { return add(std::move(p)); }
  const ParamSpec* find_param(const std::string& name) const;
  const std::vector<ParamBinding>& bindings() const { return bindings_; }

  // O{} with every bound member set from validated parameters. Throws std::logic_error when a
  // binding belongs to another options type (a plugin bug).
  template <typename O>
  O fill(const Params& params) const {
    O options{};
    for (const auto& b : bindings_) {
      if (b.options_type != std::type_index(typeid(O)))
        throw std::logic_error("parameter '" + b.name + "' is bound to another options type");
      b.assign(&options, params);
    }
    return options;
  }

 private:
  // The member a binding writes, reached from the options struct O.
  template <typename O, typename M>
  static auto field(M O::*member) {
    return [member](O& o) -> M& { return o.*member; };
  }
  template <typename O, typename N, typename M>
  static auto field(N O::*outer, M N::*member) {
    return [outer, member](O& o) -> M& { return (o.*outer).*member; };
  }

  template <typename O, typename M, typename Field>
  ParamRef bind_as(std::string name, Field member_of, ParamType type, bool explicit_type) {
    using V = typename detail::is_optional<M>::value_type;
    ParamSpec p;
    p.name = name;
    p.type = explicit_type ? type : detail::param_type_of<V>();
    if constexpr (!detail::is_optional<M>::value) {
      O defaults{};
      p.default_value = detail::to_param_value(member_of(defaults));
    }
    ParamBinding b;
    b.name = name;
    b.options_type = typeid(O);
    b.assign = [member_of, name](void* options, const Params& params) {
      M& target = member_of(*static_cast<O*>(options));
      if constexpr (detail::is_optional<M>::value) {
        if (params.has(name)) target = detail::from_params<V>(params, name);
      } else {
        target = detail::from_params<V>(params, name);
      }
    };
    bindings_.push_back(std::move(b));
    return add(std::move(p));
  }

  ParamRef add(ParamSpec p);
  std::vector<ParamSpec> params_;
  std::vector<ParamBinding> bindings_;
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
    inputs_.back().droppable = packet_droppable<T>();
    return *this;
  }
  template <typename T>
  StageSpec& optional_input(std::string port, std::string doc = {}) {
    inputs_.push_back({std::move(port), std::string(PacketTraits<T>::name), std::move(doc), true});
    inputs_.back().droppable = packet_droppable<T>();
    return *this;
  }
  template <typename T>
  StageSpec& output(std::string port, std::string doc = {}) {
    outputs_.push_back({std::move(port), std::string(PacketTraits<T>::name), std::move(doc)});
    outputs_.back().droppable = packet_droppable<T>();
    return *this;
  }

  // Ports declared in full, as read back from a plugin scan's report.
  StageSpec& add_input(PortSpec p) {
    inputs_.push_back(std::move(p));
    return *this;
  }
  StageSpec& add_output(PortSpec p) {
    outputs_.push_back(std::move(p));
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
