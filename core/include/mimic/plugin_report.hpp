// What the plugin scanner child tells its parent about a plugin: the descriptor's texts and every
// stage and resource kind it registers, with ports and parameters. The parent lists, describes and
// validates from this report alone, so no foreign code runs in the command for that; only a run
// that builds a stage opens its library (thesis-independent plumbing, the GStreamer registry idea).
//
// The text is line based: one record per line, fields separated by tabs, each field escaped
// (backslash, tab, newline, carriage return), so any byte a plugin puts in a name or a doc
// survives the trip and cannot break the framing. The reader is total: any malformed record makes
// it return an error, never a partial report.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mimic/spec.hpp"

namespace mimic {

struct PluginReport {
  std::string name, doc, compiler, role;
  std::vector<StageSpec> stages;
  std::vector<ResourceSpec> resources;
};

// Largest report the parent reads from a child; a real plugin's report is a few kilobytes.
inline constexpr size_t kMaxPluginReportBytes = 4u << 20;

std::string write_plugin_report(const PluginReport& report);
// The report, or nullopt with `why` saying which line is wrong.
std::optional<PluginReport> read_plugin_report(std::string_view text, std::string& why);

// One stage's or resource's declaration in the report's text form: equal texts mean equal
// declarations (used to check that the library opened for a run is the one that was scanned).
std::string describe_for_report(const StageSpec& spec);
std::string describe_for_report(const ResourceSpec& spec);

// The escaping used for one field (also by the verdict cache).
std::string escape_field(std::string_view s);
std::optional<std::string> unescape_field(std::string_view s);

}  // namespace mimic
