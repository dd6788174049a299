#include "param_convert.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "mimic/registry.hpp"
#include "mimic/text_format.hpp"

namespace mimic::detail {

namespace fs = std::filesystem;

SourceLoc loc_of(const YAML::Node& node, const std::string& file) {
  SourceLoc loc;
  loc.file = file;
  if (node.IsDefined()) {
    YAML::Mark m = node.Mark();
    if (!m.is_null() && m.line >= 0) {
      loc.line = m.line + 1;
      loc.column = m.column + 1;
    }
  }
  return loc;
}

namespace {

std::string quoted(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

bool parse_int(const std::string& s, int64_t& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e;
}

bool parse_real(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(out);
}

std::string range_text(const ParamSpec& p) {
  std::ostringstream os;
  os.precision(10);
  if (p.min && p.max)
    os << "[" << *p.min << ", " << *p.max << "]";
  else if (p.min)
    os << ">= " << *p.min;
  else if (p.max)
    os << "<= " << *p.max;
  if (!p.unit.empty()) os << " " << p.unit;
  return os.str();
}

bool in_range(const ParamSpec& p, double v) {
  return !(p.min && v < *p.min) && !(p.max && v > *p.max);
}

// Scalars given as one comma-separated string (from --set) become lists.
std::vector<YAML::Node> list_items(const YAML::Node& n) {
  std::vector<YAML::Node> items;
  if (n.IsSequence()) {
    for (const auto& e : n) items.push_back(e);
  } else if (n.IsScalar()) {
    std::stringstream ss(n.Scalar());
    std::string part;
    while (std::getline(ss, part, ',')) items.push_back(YAML::Node(part));
  }
  return items;
}

std::string resolve(const std::string& value, const fs::path& base) {
  if (value.empty()) return value;
  fs::path p(value);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (base / p).lexically_normal().string();
}

}  // namespace

Params convert_params(const ParamListSpec& spec, const RawValues& given, const SourceLoc& owner_loc,
                      const std::string& owner,
                      const std::map<std::string, std::string>& resource_kinds,
                      const std::vector<std::string>& reserved, Diagnostics& diag) {
  Params out;
  std::vector<std::string> names;
  for (const auto& p : spec.params()) names.push_back(p.name);

  for (const auto& [key, raw] : given) {
    if (!spec.find_param(key)) {
      auto& d = diag.error(raw.key_loc, "unknown parameter '" + key + "' for " + owner);
      auto close = closest_names(key, names);
      if (!close.empty()) d.message += "; did you mean '" + close.front() + "'?";
      std::vector<std::string> all = reserved;
      all.insert(all.end(), names.begin(), names.end());
      d.notes.push_back("expected one of: " + (all.empty() ? std::string("(none)") : join(all)));
    }
  }

  for (const auto& p : spec.params()) {
    const RawValue* raw = nullptr;
    for (const auto& [key, value] : given)
      if (key == p.name) raw = &value;  // a later entry (an override) wins
    if (!raw) {
      if (p.required) {
        diag.error(owner_loc, owner + " needs parameter '" + p.name + "' (" + to_string(p.type) +
                                  (p.unit.empty() ? "" : ", " + p.unit) + ")")
            .notes.push_back(p.doc.empty() ? "it has no default" : p.name + ": " + p.doc);
        continue;
      }
      ParamValue v = p.default_value;
      // A resource reference defaults to the resource named like the parameter; say so if absent.
      if (p.type == ParamType::resource) {
        const std::string& name = std::get<std::string>(v);
        auto it = resource_kinds.find(name);
        if (it == resource_kinds.end()) {
          diag.error(owner_loc, owner + " needs a resource of kind '" + p.resource_kind +
                                    "' (parameter '" + p.name + "', default '" + name +
                                    "'), but the pipeline declares no resource '" + name + "'")
              .notes.push_back("declare it under 'resources:', e.g. " + name +
                               ": {kind: " + p.resource_kind + ", ...}");
        } else if (it->second != p.resource_kind) {
          diag.error(owner_loc, owner + ": parameter '" + p.name + "' defaults to resource '" +
                                    name + "', which is a '" + it->second + "', not a '" +
                                    p.resource_kind + "'");
        }
      }
      out.set(p.name, std::move(v));
      continue;
    }

    const YAML::Node& n = raw->node;
    auto bad = [&](const std::string& expected) {
      diag.error(raw->loc, "parameter '" + p.name + "' of " + owner + ": expected " + expected +
                               ", got " + quoted(n));
    };
    switch (p.type) {
      case ParamType::boolean: {
        bool b = false;
        if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
          bad("true or false");
          break;
        }
        out.set(p.name, b);
        break;
      }
      case ParamType::integer: {
        int64_t i = 0;
        if (!n.IsScalar() || !parse_int(n.Scalar(), i)) {
          bad("an integer" + (p.unit.empty() ? std::string() : " (" + p.unit + ")"));
          break;
        }
        if (!in_range(p, double(i))) {
          diag.error(raw->loc, "parameter '" + p.name + "' of " + owner + " must be " +
                                   range_text(p) + ", got " + n.Scalar());
          break;
        }
        out.set(p.name, i);
        break;
      }
      case ParamType::real: {
        double d = 0;
        if (!n.IsScalar() || !parse_real(n.Scalar(), d)) {
          bad("a finite real number" + (p.unit.empty() ? std::string() : " (" + p.unit + ")"));
          break;
        }
        if (!in_range(p, d)) {
          diag.error(raw->loc, "parameter '" + p.name + "' of " + owner + " must be " +
                                   range_text(p) + ", got " + n.Scalar());
          break;
        }
        out.set(p.name, d);
        break;
      }
      case ParamType::string:
      case ParamType::path: {
        if (!n.IsScalar()) {
          bad(p.type == ParamType::path ? "a path" : "a string");
          break;
        }
        out.set(p.name,
                p.type == ParamType::path ? resolve(n.Scalar(), raw->base_dir) : n.Scalar());
        break;
      }
      case ParamType::choice: {
        if (!n.IsScalar() ||
            std::find(p.choices.begin(), p.choices.end(), n.Scalar()) == p.choices.end()) {
          auto& d =
              diag.error(raw->loc, "parameter '" + p.name + "' of " + owner + ": expected one of " +
                                       join(p.choices, " | ") + ", got " + quoted(n));
          if (n.IsScalar()) {
            auto close = closest_names(n.Scalar(), p.choices, 1);
            if (!close.empty()) d.notes.push_back("did you mean '" + close.front() + "'?");
          }
          break;
        }
        out.set(p.name, n.Scalar());
        break;
      }
      case ParamType::string_list:
      case ParamType::path_list: {
        if (!n.IsSequence() && !n.IsScalar()) {
          bad("a list of " + std::string(p.type == ParamType::path_list ? "paths" : "strings"));
          break;
        }
        std::vector<std::string> v;
        bool ok = true;
        for (const auto& item : list_items(n)) {
          if (!item.IsScalar()) {
            diag.error(loc_of(item, raw->loc.file), "parameter '" + p.name + "' of " + owner +
                                                        ": every element must be a plain value");
            ok = false;
            continue;
          }
          v.push_back(p.type == ParamType::path_list ? resolve(item.Scalar(), raw->base_dir)
                                                     : item.Scalar());
        }
        if (ok) out.set(p.name, std::move(v));
        break;
      }
      case ParamType::real_list: {
        if (!n.IsSequence() && !n.IsScalar()) {
          bad("a list of real numbers");
          break;
        }
        std::vector<double> v;
        bool ok = true;
        for (const auto& item : list_items(n)) {
          double d = 0;
          SourceLoc at = item.Mark().is_null() ? raw->loc : loc_of(item, raw->loc.file);
          if (!item.IsScalar() || !parse_real(item.Scalar(), d)) {
            diag.error(at, "parameter '" + p.name + "' of " + owner +
                               ": expected a real number in the list, got " + quoted(item));
            ok = false;
          } else if (!in_range(p, d)) {
            diag.error(at, "parameter '" + p.name + "' of " + owner + ": every element must be " +
                               range_text(p) + ", got " + item.Scalar());
            ok = false;
          }
          v.push_back(d);
        }
        if (ok) out.set(p.name, std::move(v));
        break;
      }
      case ParamType::resource: {
        if (!n.IsScalar()) {
          bad("the name of a resource");
          break;
        }
        auto it = resource_kinds.find(n.Scalar());
        if (it == resource_kinds.end()) {
          std::vector<std::string> known;
          for (const auto& [name, kind] : resource_kinds)
            if (kind == p.resource_kind) known.push_back(name);
          auto& d = diag.error(raw->loc, "parameter '" + p.name + "' of " + owner +
                                             ": unknown resource '" + n.Scalar() + "'");
          d.notes.push_back(
              known.empty() ? "the pipeline declares no resource of kind '" + p.resource_kind + "'"
                            : "resources of kind '" + p.resource_kind + "': " + join(known));
          break;
        }
        if (it->second != p.resource_kind) {
          diag.error(raw->loc, "parameter '" + p.name + "' of " + owner + ": resource '" +
                                   n.Scalar() + "' is a '" + it->second + "', expected a '" +
                                   p.resource_kind + "'");
          break;
        }
        out.set(p.name, n.Scalar());
        break;
      }
    }
  }
  return out;
}

}  // namespace mimic::detail
