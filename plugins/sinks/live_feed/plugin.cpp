// live_feed: a running demonstration as JSON lines for the operator's panel (mimic serve), see
// <mimic/live_feed/live_feed.hpp>. The file grows while the run goes and is read while it grows,
// so it is written in place (flushed line by line), not through a part file. `realtime` paces the
// run to the frames' timestamps: a replayed or synthetic source with `policy: block` waits for
// this stage, so the panel sees a demonstration at the pace the operator made it.
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mimic/live_feed/live_feed.hpp>
#include <mimic/plugin.hpp>
#include <optional>
#include <stdexcept>
#include <thread>

namespace {

struct LiveFeedOptions {
  std::optional<std::string> path;
  double max_rate_hz = 25.0;
  bool realtime = false;
};

class LiveFeed : public mimic::Stage {
 public:
  using Options = LiveFeedOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("live_feed")
        .doc(
            "appends poses, LEDs seen per camera and I/O changes as JSON lines for the operator's "
            "panel (mimic serve)");
    s.optional_input<mimic::MarkerPose>("pose", "tracked poses");
    s.optional_input<mimic::BlobSet>("blobs", "blobs found per camera");
    s.optional_input<mimic::IoEvent>("io", "I/O changes");
    s.bind_path("path", &Options::path)
        .output()
        .doc("JSON-lines file; unset: the stage writes nothing");
    s.bind("max_rate_hz", &Options::max_rate_hz)
        .unit("1/s")
        .range(0.1, 1000)
        .doc("at most this many pose lines and blob lines a second of demonstration time");
    s.bind("realtime", &Options::realtime)
        .doc("pace the run to the frames' timestamps (a synthetic or replayed demonstration)");
  }
  LiveFeed(const mimic::StageContext&, const Options& o)
      : pose_rate_(o.max_rate_hz), blob_rate_(o.max_rate_hz), realtime_(o.realtime) {
    if (!o.path) return;
    path_ = *o.path;
    file_ = std::fopen(o.path->c_str(), "w");
    if (!file_)
      throw std::runtime_error("live_feed: cannot write '" + *o.path +
                               "': " + std::strerror(errno));
  }
  ~LiveFeed() override {
    if (file_) std::fclose(file_);
  }
  void process(const mimic::Input& in, mimic::Emitter&) override {
    if (in.packet.holds<mimic::MarkerPose>()) {
      const auto& p = in.packet.get<mimic::MarkerPose>();
      ++counts_.seen;
      counts_.lost += p.status != mimic::PoseStatus::ok;
      pace(p.t_s);
      if (pose_rate_.pass(p.t_s)) write(mimic::live_feed::pose_line(p, counts_));
    } else if (in.packet.holds<mimic::BlobSet>()) {
      const auto& b = in.packet.get<mimic::BlobSet>();
      if (blob_rate_.pass(b.t_s)) write(mimic::live_feed::blobs_line(b));
    } else {
      write(mimic::live_feed::io_line(in.packet.get<mimic::IoEvent>()));
    }
  }
  void finish(mimic::Emitter&) override { write(mimic::live_feed::end_line(counts_)); }

 private:
  void write(const std::string& line) {
    if (!file_) return;
    if (std::fputs(line.c_str(), file_) < 0 || std::fputc('\n', file_) < 0 ||
        std::fflush(file_) != 0)
      throw std::runtime_error("live_feed: cannot write '" + path_ +
                               "': " + std::string(std::strerror(errno)));
  }
  // Sleeps until the wall clock has advanced as far as the demonstration's time since its first
  // frame (never before: a slow chain is not made slower).
  void pace(double t_s) {
    if (!realtime_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!t0_) {
      t0_ = t_s;
      wall0_ = now;
      return;
    }
    const auto due = wall0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(t_s - *t0_));
    if (due > now) std::this_thread::sleep_until(due);
  }

  std::string path_;
  std::FILE* file_ = nullptr;
  mimic::live_feed::Counts counts_;
  mimic::live_feed::RateLimit pose_rate_, blob_rate_;
  bool realtime_;
  std::optional<double> t0_;
  std::chrono::steady_clock::time_point wall0_;
};

}  // namespace

MIMIC_PLUGIN("live_feed", "live feed for the operator's panel") { registrar.add_stage<LiveFeed>(); }
