// recorder: a sink that records the take into one SQLite file as it happens (frame sets' blobs,
// images on request, poses, I/O events, and what ran: pipeline, calibration and marker files,
// command line, version). It commits on its own clock, so a killed run loses at most
// commit_period_s; docs/recording.md gives the schema and the guarantees.
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>
#include <mimic/packets/blobs.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/packets/io_event.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/pipeline.hpp>
#include <mimic/plugin.hpp>
#include <mimic/recorder/take.hpp>
#include <mimic/runtime.hpp>
#include <mimic/version.hpp>
#include <sstream>

namespace {

namespace rec = mimic::recorder;

struct RecorderOptions {
  std::optional<std::string> path;
  std::string dir = "takes";
  std::string note;
  bool images = false;
  double commit_period_s = 0.05;
  std::string synchronous = "normal";
};

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string read_file(const std::filesystem::path& p, size_t max_bytes) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  std::string s;
  s.resize(max_bytes + 1);
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  s.resize(static_cast<size_t>(in.gcount()));
  if (s.size() > max_bytes)
    throw std::runtime_error(p.string() + ": larger than " + std::to_string(max_bytes >> 20) +
                             " MiB, not recorded into the take");
  return s;
}

// The command line as typed, so that a take says which --set overrides it ran with.
std::string command_line() {
  const std::string raw = read_file("/proc/self/cmdline", 1 << 20);
  std::string out;
  std::string arg;
  for (char c : raw) {
    if (c != '\0') {
      arg += c;
      continue;
    }
    if (!out.empty()) out += ' ';
    out += arg.find_first_of(" \t'\"") == std::string::npos ? arg : "'" + arg + "'";
    arg.clear();
  }
  return out;
}

std::string default_take_name() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "take-%Y%m%d-%H%M%S", &tm);
  return std::string(buf) + "-" + std::to_string(getpid()) + ".sqlite";
}

class Recorder : public mimic::Stage {
 public:
  using Options = RecorderOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("recorder")
        .doc(
            "records the take into one SQLite file (WAL): metadata, blobs, images, poses, I/O; "
            "commits on its own clock");
    s.optional_input<mimic::FrameSet>("frames", "frame sets (pixels kept when images: true)");
    s.optional_input<mimic::BlobSet>("blobs", "the detector's blobs of every frame set");
    s.optional_input<mimic::MarkerPose>("pose", "marker poses");
    s.optional_input<mimic::IoEvent>("io", "I/O events");
    s.bind_path("path", &Options::path)
        .output()
        .doc("the take file (unset: dir/take-<UTC time>-<pid>.sqlite); never overwritten");
    s.bind_path("dir", &Options::dir)
        .output_folder()
        .doc("folder for takes named by time, when path is unset");
    s.bind("note", &Options::note).doc("the operator's note, kept with the take");
    s.bind("images", &Options::images).doc("also record every frame's pixels (large)");
    s.bind("commit_period_s", &Options::commit_period_s)
        .unit("s")
        .range(0.001, 0.1)
        .doc("longest time between commits: what a killed run may lose at most");
    s.bind_choice("synchronous", &Options::synchronous, {"normal", "full"})
        .doc("normal: survives a killed process; full: also a power loss (fsync per commit)");
  }

  Recorder(const mimic::StageContext& ctx, const Options& o) : ctx_(ctx) {
    const std::filesystem::path path = o.path ? std::filesystem::path(*o.path)
                                              : std::filesystem::path(o.dir) / default_take_name();
    if (!o.path) std::filesystem::create_directories(o.dir);
    rec::TakeMeta meta;
    meta.take_id = path.stem().string();
    meta.mimic_version = MIMIC_VERSION_STRING;
    meta.note = o.note;
    meta.command = command_line();
    meta.start_unix_s = unix_now_s();
    if (ctx.pipeline) {
      meta.pipeline_file = ctx.pipeline->file.string();
      meta.pipeline_text = read_file(ctx.pipeline->file, rec::kMaxRecordedFileBytes);
      meta.files = rec::pipeline_files(*ctx.pipeline);
    }
    rec::WriterOptions w;
    w.commit_period_s = o.commit_period_s;
    w.synchronous_full = o.synchronous == "full";
    w.images = o.images;
    writer_ = std::make_unique<rec::TakeWriter>(path, meta, w);
    std::cerr << "recorder: recording the take into " << path.string() << "\n";
  }

  void process(const mimic::Input& in, mimic::Emitter&) override {
    const double now = unix_now_s();
    const auto& p = in.packet;
    if (p.holds<mimic::BlobSet>())
      writer_->add_blobs(p.get<mimic::BlobSet>(), now);
    else if (p.holds<mimic::FrameSet>())
      writer_->add_frames(p.get<mimic::FrameSet>(), now);
    else if (p.holds<mimic::MarkerPose>())
      writer_->add_pose(p.get<mimic::MarkerPose>(), now);
    else if (p.holds<mimic::IoEvent>())
      writer_->add_io(p.get<mimic::IoEvent>(), now);
  }

  // The take ends with the stream, also after another stage failed: what arrived is the record
  // of what happened, and says that the run failed.
  void finish(mimic::Emitter&) override {
    const mimic::RunEnding ending = mimic::run_ending();
    if (!ending.failure.empty())
      end_take("failure", ending.failure);
    else
      end_take(ctx_.stopping() ? "stop request" : "end of stream", {});
  }

  // Not finished by the run: this or another stage failed (perhaps before the first frame), a
  // finite source was cut short, or --strict withheld the end.
  ~Recorder() override {
    if (ended_) return;
    try {
      const mimic::RunEnding ending = mimic::run_ending();
      if (!ending.failure.empty())
        end_take("failure", ending.failure);
      else if (!ending.cut_short_by.empty())
        end_take("cut short", {});
      else
        end_take("not finished", {});
    } catch (const std::exception& e) {
      std::cerr << "recorder: " << writer_->path().string() << ": " << e.what() << "\n";
    } catch (...) {
      // A destructor must not throw; the take keeps its last commit.
    }
  }

 private:
  mimic::StageContext ctx_;
  std::unique_ptr<rec::TakeWriter> writer_;
  bool ended_ = false;

  // A failed run that recorded nothing leaves no take; any other take is closed with its reason.
  void end_take(const std::string& reason, const std::string& failure) {
    ended_ = true;
    if (!failure.empty() && !writer_->recorded_anything()) {
      writer_->discard();
      std::cerr << "recorder: the run failed before anything was recorded; no take left ("
                << writer_->path().string() << " removed)\n";
      return;
    }
    if (!failure.empty()) writer_->set_meta("failure", failure);
    const auto stats = writer_->stats();
    writer_->close(reason);
    std::cerr << "recorder: " << writer_->path().string() << ": " << stats.frames << " frame sets, "
              << stats.poses << " poses, " << stats.io_events << " I/O events, " << stats.images
              << " images" << (failure.empty() ? "" : " (the run failed)") << "\n";
  }
};

}  // namespace

MIMIC_PLUGIN("recorder", "take recorder (SQLite)") { registrar.add_stage<Recorder>(); }
