// `io_csv`: a recorded I/O CSV (t,signal,value) as an I/O event stream.
#include <mimic/plugin.hpp>
#include <mimic/trajectory_io.hpp>

namespace {

struct IoCsvOptions {
  std::string path;
};

class IoCsv : public mimic::Source {
 public:
  using Options = IoCsvOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("io_csv").doc("reads an I/O CSV: t,signal,value (s, name, 0/1 for digital signals)");
    s.output<mimic::IoEvent>("events");
    s.bind_path("path", &Options::path).required().doc("the I/O CSV file");
  }
  IoCsv(const mimic::StageContext&, const Options& o) : path_(o.path) {}
  bool produce(mimic::Emitter& out) override {
    if (!loaded_) {
      events_ = mimic::read_io_csv(path_);
      loaded_ = true;
    }
    if (next_ >= events_.size()) return false;
    const auto& e = events_[next_++];
    out.emit("events", mimic::Packet::make(e, -1, e.t_s));
    return next_ < events_.size();
  }

 private:
  std::string path_;
  std::vector<mimic::IoEvent> events_;
  size_t next_ = 0;
  bool loaded_ = false;
};

}  // namespace

MIMIC_PLUGIN("io_csv", "I/O CSV file source") { registrar.add_stage<IoCsv>(); }
