// A pipeline file, parsed and completely validated before anything runs.
//
//   version: 1
//   resources:
//     rig:    {kind: rig_calibration, calibration: rigs/demonstrator.yaml}
//   stages:
//     source: {plugin: synthetic_rig, policy: block, rig: rig}
//     detect: {plugin: led_blobs, inputs: {frames: source.frames}, threshold: 40}
//
// A stage's keys are `plugin` (its stage kind), `inputs` (port: stage.port), `policy` (sources:
// block | drop_oldest), `queue` (input queue capacity) and its parameters. A resource's keys are
// `kind` and its fields.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mimic/diagnostics.hpp"
#include "mimic/registry.hpp"

namespace mimic {

// `--set NAME.key=value`, in command-line order (a later one wins).
struct Override {
  std::string target;  // stage or resource name
  std::string key;     // parameter, field, or "plugin"
  std::string value;
  std::string text;  // the whole argument, for messages
};
// Parses "NAME.key=value"; returns false (and says why) when malformed.
bool parse_override(const std::string& arg, Override& out, std::string& why);

enum class SourcePolicy : uint8_t { block, drop_oldest };

struct Connection {
  std::string port;  // this stage's input port
  int port_index = 0;
  std::string from_stage, from_port;
  int from_stage_index = 0, from_port_index = 0;
  SourceLoc loc;
};

struct PipelineStage {
  std::string name;
  std::string kind;
  const StageFactory* factory = nullptr;
  Params params;
  std::vector<Connection> inputs;
  SourcePolicy policy = SourcePolicy::block;
  int queue_capacity = 16;
  SourceLoc loc;
};

struct PipelineResource {
  std::string name;
  std::string kind;
  const ResourceFactory* factory = nullptr;
  Params fields;
  SourceLoc loc;
  std::shared_ptr<const void> value;  // loaded during validation
};

struct Pipeline {
  std::filesystem::path file;
  std::vector<PipelineResource> resources;
  std::vector<PipelineStage> stages;  // in topological order after validation
  int stage_index(const std::string& name) const;
};

// Parses and validates; every problem goes into `diag`. Loads only the plugins the file names,
// and loads every resource (reading calibration files and the like), so that their errors are
// reported before a run.
Pipeline load_pipeline(const std::filesystem::path& file, const std::vector<Override>& overrides,
                       Registry& registry, Diagnostics& diag);

// The same from text (for tests and fuzzing); `file` names it in messages and is the base for
// relative paths.
Pipeline load_pipeline_text(const std::string& text, const std::filesystem::path& file,
                            const std::vector<Override>& overrides, Registry& registry,
                            Diagnostics& diag);

}  // namespace mimic
