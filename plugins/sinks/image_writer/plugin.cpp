// image_writer: a sink writing every camera's frames as PNG files <dir>/cam<i>/<frame>.png,
// readable back with image_files (paths: [<dir>/cam0/*.png, <dir>/cam1/*.png]).
#include <cstdio>
#include <filesystem>
#include <mimic/image_writer/png_writer.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/plugin.hpp>

namespace {

struct ImageWriterOptions {
  std::string dir;
  std::string prefix = "cam";
};

class ImageWriter : public mimic::Stage {
 public:
  using Options = ImageWriterOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("image_writer")
        .doc("writes per-camera PNG sequences: <dir>/cam<i>/<frame, 6 digits>.png");
    s.input<mimic::FrameSet>("frames");
    s.bind_path("dir", &Options::dir).output_folder().required().doc("output folder (created)");
    s.bind("prefix", &Options::prefix).doc("camera folder prefix");
  }
  ImageWriter(const mimic::StageContext&, const Options& o) : dir_(o.dir), prefix_(o.prefix) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec)
      throw std::runtime_error("image_writer: cannot create " + dir_.string() + " (" +
                               ec.message() + ")");
  }
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    const auto& fs = in.packet.get<mimic::FrameSet>();
    for (size_t c = 0; c < fs.cameras.size(); ++c) {
      const auto& cf = fs.cameras[c];
      if (!cf.ok || cf.image.empty()) {
        out.warn("image_writer: frame " + std::to_string(fs.frame) + " camera " +
                 std::to_string(c) + " not written (" +
                 (cf.status.empty() ? "empty image" : cf.status) + ")");
        continue;
      }
      const auto folder = dir_ / (prefix_ + std::to_string(c));
      if (c >= made_.size()) made_.resize(c + 1, false);
      if (!made_[c]) {
        std::error_code ec;
        std::filesystem::create_directories(folder, ec);
        made_[c] = true;
      }
      char name[32];
      std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(fs.frame));
      mimic::image_writer::write_png(cf.image, folder / name);
    }
  }

 private:
  std::filesystem::path dir_;
  std::string prefix_;
  std::vector<bool> made_;
};

}  // namespace

MIMIC_PLUGIN("image_writer", "per-camera PNG sequence writer") {
  registrar.add_stage<ImageWriter>();
}
