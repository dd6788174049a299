// image_files: a source reading one image sequence per camera. Frame i is the i-th file of every
// camera's glob (sorted by name). The files say what they hold: 3- or 4-channel files are colour
// (rgb8), 1-channel files raw Bayer mosaics in `bayer_pattern`.
#include <array>
#include <map>
#include <mimic/image_files/image_io.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>
#include <optional>

namespace {

namespace io = mimic::image_files;

struct ImageFilesOptions {
  std::vector<std::string> paths;
  std::string pixel_format = "auto";
  std::string bayer_pattern = "rggb";
  std::optional<std::string> timestamps;
  double fps = 25.0;
  std::string on_bad_frame = "fail";
  int width = 0;
  int height = 0;
};

class ImageFiles : public mimic::Source {
 public:
  using Options = ImageFilesOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("image_files")
        .doc("per-camera image sequences (PNG, ...) from disk, one glob per camera");
    s.output<mimic::FrameSet>("frames", "one frame per file index, every camera");
    s.bind_paths("paths", &Options::paths)
        .required()
        .non_empty()
        .doc("one glob per camera (e.g. rec/cam0/*.png), files sorted by name");
    s.bind_choice("pixel_format", &Options::pixel_format,
                  {"auto", "rgb8", "bgr8", "bayer_rggb8", "mono8"})
        .doc(
            "auto: the file says (3 or 4 channels: rgb8, 1 channel: raw Bayer in bayer_pattern); "
            "a named format must match every file's channel count, else an error naming the file");
    s.bind_choice("bayer_pattern", &Options::bayer_pattern, {"rggb", "bggr", "grbg", "gbrg"})
        .doc(
            "colour filter layout of 1-channel files (top-left 2x2 cell); rggb is passed on raw "
            "(bayer_rggb8), the others are demosaiced to rgb8");
    s.bind_path("timestamps", &Options::timestamps).doc("CSV frame,t_s (s); else frame / fps");
    s.bind("fps", &Options::fps)
        .range(0.1, 10000.0)
        .unit("1/s")
        .doc("frame rate when there are no timestamps");
    s.bind_choice("on_bad_frame", &Options::on_bad_frame, {"fail", "skip"})
        .doc(
            "a missing, unreadable or wrongly sized file: stop with an error, or keep the slot "
            "with ok = false, warn and count");
    s.optional_resource<mimic::RigCalibration>("rig").doc(
        "the rig calibration the frames are for: one glob per camera of it, and a file of "
        "another size than its image_width x image_height is an error (found from the PNG or "
        "JPEG header, before decoding)");
    s.bind("width", &Options::width)
        .at_least(0)
        .unit("px")
        .doc("expected width (0: that of the first good file)");
    s.bind("height", &Options::height)
        .at_least(0)
        .unit("px")
        .doc("expected height (0: that of the first good file)");
  }

  ImageFiles(const mimic::StageContext& ctx, const Options& o)
      : skip_(o.on_bad_frame == "skip"), fps_(o.fps), width_(o.width), height_(o.height) {
    rig_ = ctx.optional_resource<mimic::RigCalibration>("rig");
    rig_name_ = ctx.resource_name("rig");
    if (rig_) use_rig_size(o);
    format_.pattern = io::parse_bayer_pattern(o.bayer_pattern);
    if (o.pixel_format != "auto") format_.format = io::parse_pixel_format(o.pixel_format);
    if (format_.format == mimic::PixelFormat::bayer_rggb8 &&
        format_.pattern != io::BayerPattern::rggb)
      throw std::runtime_error("image_files: pixel_format bayer_rggb8 contradicts bayer_pattern " +
                               o.bayer_pattern +
                               " (leave pixel_format at auto to read other patterns)");
    const auto& globs = o.paths;
    if (globs.empty())
      throw std::runtime_error("image_files: 'paths' is empty (one glob per camera)");
    for (const auto& g : globs) {
      files_.push_back(io::glob(g));
      if (files_.back().empty())
        throw std::runtime_error("image_files: no file matches '" + g + "'");
      count_ = std::max(count_, files_.back().size());
    }
    if (rig_ && globs.size() != rig_->cameras.size())
      throw std::runtime_error("image_files: " + std::to_string(globs.size()) +
                               " glob(s) in 'paths', but the rig calibration '" + rig_name_ +
                               "' has " + std::to_string(rig_->cameras.size()) +
                               " cameras (one glob per camera, in its order)");
    for (size_t c = 0; c < files_.size(); ++c)
      if (files_[c].size() != count_ && !skip_)
        throw std::runtime_error("image_files: camera " + std::to_string(c) + " ('" + globs[c] +
                                 "') has " + std::to_string(files_[c].size()) +
                                 " files, other cameras " + std::to_string(count_) +
                                 " (set on_bad_frame: skip to keep going)");
    if (o.timestamps) {
      times_ = io::read_timestamps(*o.timestamps);
      if (times_.size() < count_)
        throw std::runtime_error("image_files: timestamps " + *o.timestamps + " has " +
                                 std::to_string(times_.size()) + " rows for " +
                                 std::to_string(count_) + " frames");
    }
    formats_.resize(files_.size());
    first_file_.resize(files_.size());
  }

  bool produce(mimic::Emitter& out) override {
    if (next_ == 0) out.expect_frames(int64_t(count_));  // the progress line's total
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
      const auto& file = files_[c][next_];
      auto loaded = io::load_image(file, format_, width_, height_);
      if (loaded.contradiction) throw std::runtime_error("image_files: " + loaded.status);
      // No frame of a camera whose images have another size than its calibration can be used.
      if (loaded.wrong_size && rig_)
        throw std::runtime_error("image_files: camera " + std::to_string(c) + ": " + loaded.status +
                                 " (the image size of the rig calibration '" + rig_name_ + "')");
      if (!loaded.ok) {
        bad(out, c, cf, loaded.status);
        continue;
      }
      // A camera's files all hold one kind of image: a colour file amid mosaics is refused.
      if (formats_[c] && *formats_[c] != loaded.image.format)
        throw std::runtime_error(
            "image_files: file " + file.string() + " holds " + to_string(loaded.image.format) +
            ", but " + first_file_[c].string() + " of the same camera " + to_string(*formats_[c]));
      if (!formats_[c]) {
        formats_[c] = loaded.image.format;
        first_file_[c] = file;
      }
      // The first good file fixes the size every later file of every camera must have: one rig
      // calibration has one image size.
      if (width_ <= 0) {
        width_ = loaded.image.width;
        height_ = loaded.image.height;
      }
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

  // The expected size is the calibration's; explicit width/height must agree with it.
  void use_rig_size(const Options& o) {
    if ((o.width > 0 && o.width != rig_->image_width) ||
        (o.height > 0 && o.height != rig_->image_height))
      throw std::runtime_error("image_files: width/height " + std::to_string(o.width) + "x" +
                               std::to_string(o.height) + " contradict the rig calibration '" +
                               rig_name_ + "' (" + std::to_string(rig_->image_width) + "x" +
                               std::to_string(rig_->image_height) + ")");
    width_ = rig_->image_width;
    height_ = rig_->image_height;
  }

  std::shared_ptr<const mimic::RigCalibration> rig_;
  std::string rig_name_;
  io::ReadFormat format_;
  bool skip_;
  double fps_;
  int width_, height_;
  std::vector<std::vector<std::filesystem::path>> files_;
  std::vector<std::optional<mimic::PixelFormat>> formats_;
  std::vector<std::filesystem::path> first_file_;
  std::vector<double> times_;
  size_t count_ = 0, next_ = 0, bad_ = 0;
  std::map<size_t, size_t> bad_per_camera_;
  bool reported_ = false;
};

}  // namespace

MIMIC_PLUGIN("image_files", "per-camera image sequences from disk") {
  registrar.add_stage<ImageFiles>();
}
