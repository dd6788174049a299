// image_files: a source reading one image sequence per camera (issue 3 point 4). Frame i is the
// i-th file of every camera's glob (sorted by name).
#include <array>
#include <map>
#include <mimic/packets/frames.hpp>
#include <mimic/plugin.hpp>

#include "image_io.hpp"

namespace {

namespace io = mimic::image_files;

class ImageFiles : public mimic::Source {
 public:
  static void declare(mimic::StageSpec& s) {
    s.name("image_files")
        .doc("per-camera image sequences (PNG, ...) from disk, one glob per camera");
    s.output<mimic::FrameSet>("frames", "one frame per file index, every camera");
    s.required("paths", mimic::ParamType::path_list)
        .doc("one glob per camera (e.g. rec/cam0/*.png), files sorted by name");
    s.choice("pixel_format", "bayer_rggb8", {"rgb8", "bgr8", "bayer_rggb8", "mono8"})
        .doc("what the files hold: colour files for rgb8/bgr8, single-channel for bayer/mono");
    s.optional("timestamps", mimic::ParamType::path).doc("CSV frame,t_s (s); else frame / fps");
    s.real("fps", 25.0)
        .range(0.1, 10000.0)
        .unit("1/s")
        .doc("frame rate when there are no timestamps");
    s.choice("on_bad_frame", "fail", {"fail", "skip"})
        .doc(
            "a missing, unreadable or wrongly sized file: stop with an error, or keep the slot "
            "with ok = false, warn and count");
    s.integer("width", 0)
        .at_least(0)
        .unit("px")
        .doc("expected width (0: that of the first good file)");
    s.integer("height", 0)
        .at_least(0)
        .unit("px")
        .doc("expected height (0: that of the first good file)");
  }

  explicit ImageFiles(const mimic::StageContext& ctx)
      : format_(io::parse_pixel_format(ctx.params.string("pixel_format"))),
        skip_(ctx.params.string("on_bad_frame") == "skip"),
        fps_(ctx.params.real("fps")),
        width_(static_cast<int>(ctx.params.integer("width"))),
        height_(static_cast<int>(ctx.params.integer("height"))) {
    const auto& globs = ctx.params.strings("paths");
    if (globs.empty())
      throw std::runtime_error("image_files: 'paths' is empty (one glob per camera)");
    for (const auto& g : globs) {
      files_.push_back(io::glob(g));
      if (files_.back().empty())
        throw std::runtime_error("image_files: no file matches '" + g + "'");
      count_ = std::max(count_, files_.back().size());
    }
    for (size_t c = 0; c < files_.size(); ++c)
      if (files_[c].size() != count_ && !skip_)
        throw std::runtime_error("image_files: camera " + std::to_string(c) + " ('" + globs[c] +
                                 "') has " + std::to_string(files_[c].size()) +
                                 " files, other cameras " + std::to_string(count_) +
                                 " (set on_bad_frame: skip to keep going)");
    if (ctx.params.has("timestamps")) {
      times_ = io::read_timestamps(ctx.params.string("timestamps"));
      if (times_.size() < count_)
        throw std::runtime_error("image_files: timestamps " + ctx.params.string("timestamps") +
                                 " has " + std::to_string(times_.size()) + " rows for " +
                                 std::to_string(count_) + " frames");
    }
    sizes_.assign(files_.size(), {width_, height_});
  }

  bool produce(mimic::Emitter& out) override {
    if (next_ >= count_) {
      if (!reported_ && bad_ > 0) {
        std::string per;
        for (const auto& [c, n] : bad_per_camera_)
          per += (per.empty() ? "" : ", ") +
                 ("camera " + std::to_string(c) + ": " + std::to_string(n));
        out.warn("image_files: skipped " + std::to_string(bad_) + " bad frame(s) of " +
                 std::to_string(count_ * files_.size()) + " (" + per + ")");
        reported_ = true;
      }
      return false;
    }
    mimic::FrameSet fs;
    fs.frame = static_cast<int64_t>(next_);
    fs.t_s = times_.empty() ? static_cast<double>(next_) / fps_ : times_[next_];
    fs.cameras.resize(files_.size());
    for (size_t c = 0; c < files_.size(); ++c) {
      auto& cf = fs.cameras[c];
      if (next_ >= files_[c].size()) {
        bad(out, c, cf,
            "camera " + std::to_string(c) + " has no file for frame " + std::to_string(next_));
        continue;
      }
      auto loaded = io::load_image(files_[c][next_], format_, sizes_[c][0], sizes_[c][1]);
      if (!loaded.ok) {
        bad(out, c, cf, loaded.status);
        continue;
      }
      // The first good file fixes the size every later file of this camera must have.
      if (sizes_[c][0] <= 0) sizes_[c] = {loaded.image.width, loaded.image.height};
      cf.image = std::move(loaded.image);
    }
    const int64_t frame = fs.frame;
    const double t = fs.t_s;
    out.emit("frames", mimic::Packet::make(std::move(fs), frame, t));
    ++next_;
    return true;
  }

 private:
  void bad(mimic::Emitter& out, size_t camera, mimic::CameraFrame& cf, const std::string& status) {
    if (!skip_) throw std::runtime_error("image_files: " + status);
    cf.ok = false;
    cf.status = status;
    ++bad_;
    ++bad_per_camera_[camera];
    out.warn("image_files: frame " + std::to_string(next_) + " skipped: " + status);
  }

  mimic::PixelFormat format_;
  bool skip_;
  double fps_;
  int width_, height_;
  std::vector<std::vector<std::filesystem::path>> files_;
  std::vector<std::array<int, 2>> sizes_;
  std::vector<double> times_;
  size_t count_ = 0, next_ = 0, bad_ = 0;
  std::map<size_t, size_t> bad_per_camera_;
  bool reported_ = false;
};

}  // namespace

MIMIC_PLUGIN("image_files", "per-camera image sequences from disk (issue 3)") {
  registrar.add_stage<ImageFiles>();
}
