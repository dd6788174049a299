// Converting raw YAML values into validated parameter values against a declaration. Used for
// stage parameters and resource fields alike, by the pipeline loader and the stage harness.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "mimic/diagnostics.hpp"
#include "mimic/spec.hpp"

namespace mimic::detail {

struct RawValue {
  YAML::Node node;
  SourceLoc loc;  // of the value
  SourceLoc key_loc;
  std::filesystem::path base_dir;  // relative paths resolve against this
};

// Ordered like the file, so that errors come out in reading order.
using RawValues = std::vector<std::pair<std::string, RawValue>>;

SourceLoc loc_of(const YAML::Node& node, const std::string& file);

// `owner` names the thing in messages: "stage 'detect' (led_blobs)". `resource_kinds` maps the
// pipeline's resource names to their kinds, for `resource` parameters. `reserved` are keys the
// caller handles itself (plugin, inputs, ...), listed in the unknown-key note.
Params convert_params(const ParamListSpec& spec, const RawValues& given, const SourceLoc& owner_loc,
                      const std::string& owner,
                      const std::map<std::string, std::string>& resource_kinds,
                      const std::vector<std::string>& reserved, Diagnostics& diag);

// Calls `f(key, key_node, value_node)` for every entry of a mapping, reporting duplicate keys
// and non-scalar keys; returns false (after reporting) when `map` is not a mapping.
template <typename F>
bool for_each_entry(const YAML::Node& map, const std::string& file, const std::string& what,
                    Diagnostics& diag, F f) {
  if (!map.IsMap()) {
    diag.error(loc_of(map, file), what + " must be a mapping of key: value entries");
    return false;
  }
  std::map<std::string, SourceLoc> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) {
      diag.error(loc_of(it->first, file), "a key in " + what + " must be a plain word");
      continue;
    }
    std::string key = it->first.Scalar();
    SourceLoc here = loc_of(it->first, file);
    auto [pos, fresh] = seen.emplace(key, here);
    if (!fresh) {
      diag.error(here, "duplicate key '" + key + "' in " + what)
          .notes.push_back("first given at " + pos->second.str());
      continue;
    }
    f(key, it->first, it->second);
  }
  return true;
}

}  // namespace mimic::detail
