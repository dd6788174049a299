// What a plugin author implements. A stage kind is a class with
//   static void declare(mimic::StageSpec&);          // ports and parameters, once
//   explicit Kind(const mimic::StageContext&);       // read parameters and resources
// and overrides of process() / finish() (or produce() and live() for a source). The runtime calls
// each stage from one thread at a time, so a stage needs no locking of its own state.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mimic/packet.hpp"
#include "mimic/params.hpp"
#include "mimic/resource_kind.hpp"
#include "mimic/spec.hpp"

namespace mimic {

struct Pipeline;

// Where a stage's emitted packets go. Emitting on an undeclared port is a plugin bug and throws.
class Emitter {
 public:
  virtual ~Emitter() = default;
  virtual void emit(int port, Packet p) = 0;
  void emit(const std::string& port, Packet p);
  // Non-fatal news for the user ("camera 1: frame 42 skipped"), printed on stderr and counted.
  virtual void warn(const std::string& message) = 0;
  // A line of the summary the run ends with, under `key` ("glitches": "12 removed, worst ...");
  // a later line with the same key replaces it. Counted facts of known packet types (poses, the
  // trajectory, the plan, the program) are summarised by the runtime without it.
  virtual void summary(const std::string& key, const std::string& line) {
    (void)key;
    (void)line;
  }
  // A source that knows how many frame sets it will produce, for the progress line's total and
  // time left.
  virtual void expect_frames(int64_t total) { (void)total; }
  const StageSpec* spec = nullptr;
};

struct Input {
  int port = 0;  // index into StageSpec::inputs()
  const std::string* port_name = nullptr;
  const Packet& packet;
};

// Shared resources (rig calibration, marker model, robot cell) are built once per run by the
// resource kind's loader and handed to every stage that names them. Each value carries the kind it
// was loaded as, and is read back only as the type of that kind.
class Resources {
 public:
  // Throws std::runtime_error when there is no resource `name`, or when it is of another kind than
  // T's (ResourceTraits<T>::kind); a value added without a kind is not checked.
  template <typename T>
  std::shared_ptr<const T> get(const std::string& name) const {
    return std::static_pointer_cast<const T>(checked(name, ResourceTraits<T>::kind));
  }
  std::shared_ptr<const void> find(const std::string& name) const;
  // `kind` is the resource kind the value was loaded as ("rig_calibration").
  void add(const std::string& name, const std::string& kind, std::shared_ptr<const void> value);
  template <typename T>
  void add(const std::string& name, std::shared_ptr<const T> value) {
    add(name, std::string(ResourceTraits<T>::kind), std::move(value));
  }

 private:
  struct Item {
    std::string name, kind;
    std::shared_ptr<const void> value;
  };
  std::shared_ptr<const void> checked(const std::string& name, std::string_view kind) const;
  std::vector<Item> items_;
};

struct StageContext {
  std::string name;  // the stage's name in the pipeline
  const StageSpec* spec = nullptr;
  Params params;
  const Resources* resources = nullptr;
  const std::atomic<bool>* stop_requested = nullptr;  // set on SIGINT / SIGTERM / a failure
  // The validated pipeline the stage runs in (its file, resources and stages), for stages that
  // record what ran (the recorder); null when a stage is built alone (the test harness).
  const Pipeline* pipeline = nullptr;

  // The resource named by a `resource` parameter: ctx.resource<RigCalibration>("rig"). Throws
  // std::logic_error when the stage did not declare `param` as a resource of T's kind (a plugin
  // bug), std::runtime_error when the resource handed over is of another kind.
  template <typename T>
  std::shared_ptr<const T> resource(const std::string& param) const {
    check_resource_param(param, ResourceTraits<T>::kind);
    return resources->get<T>(params.string(param));
  }
  // The resource named by an optional resource parameter (ParamListSpec::optional_resource), or
  // null when the pipeline names none; checked like resource().
  template <typename T>
  std::shared_ptr<const T> optional_resource(const std::string& param) const {
    check_resource_param(param, ResourceTraits<T>::kind);
    if (!params.has(param)) return nullptr;
    return resources->get<T>(params.string(param));
  }
  // The name of the resource a resource parameter names ("" when an optional one is unset), for
  // messages.
  std::string resource_name(const std::string& param) const;
  bool stopping() const { return stop_requested && stop_requested->load(); }
  void check_resource_param(const std::string& param, std::string_view kind) const;
  // The stage's options struct, filled from its bound parameters (StageSpec::bind).
  template <typename O>
  O options() const {
    return spec->fill<O>(params);
  }
};

class Stage {
 public:
  virtual ~Stage() = default;
  // One packet on one input. Packets of one input arrive in the order they were emitted.
  virtual void process(const Input& in, Emitter& out) {
    (void)in;
    (void)out;
  }
  // Every input has ended: emit what was accumulated (an accumulator emits its trajectory here,
  // and a batch stage after it runs then). Runs once, also after a stop request that ends a live
  // source; not after a stop that cuts a finite source short (its outputs would be partial, so
  // a sink that commits its file here writes nothing final).
  virtual void finish(Emitter& out) { (void)out; }
};

class Source : public Stage {
 public:
  // Produce the next packet(s); return false at the end of the stream. Called in a loop on the
  // source's own thread until it returns false or a stop is requested.
  virtual bool produce(Emitter& out) = 0;
  // Whether a stop request is this source's normal end. A live source (cameras, a hardware link,
  // a session played as live) has no end of its own: stopping it ends the demonstration, every
  // stage finishes and writes its outputs. A finite one (a file, a replay) stopped early was cut
  // short: nothing final is written. A source run with `policy: drop_oldest` counts as live
  // whatever it answers.
  virtual bool live() const { return false; }
};

// How the runtime builds a stage: filled by Registrar::add_stage<T>() from T::declare and T's
// constructor.
struct StageFactory {
  StageSpec spec;
  std::function<std::unique_ptr<Stage>(const StageContext&)> create;
  std::string plugin_file;  // filled in by the loader
};

struct ResourceFactory {
  ResourceSpec spec;
  // Loads the resource from its validated fields; throws std::runtime_error with a message that
  // names the file and the problem.
  std::function<std::shared_ptr<const void>(const Params&)> load;
  std::string plugin_file;
};

}  // namespace mimic
