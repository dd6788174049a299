// Frames that cannot match the calibration: image files of another size than the rig
// calibration's, a PNG decompression bomb, damaged headers, a glob count unlike the camera count,
// an empty `paths`. The images are written by make_images.py (OpenCV and zlib, independent of
// the reader); each case runs the real `mimic` command, and the header reader is also checked
// directly against the sizes the files were written with.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mimic/image_files/image_header.hpp>
#include <mimic/image_files/image_io.hpp>
#include <string>

#include "hostile/hostile_util.hpp"

namespace fs = std::filesystem;
namespace io = mimic::image_files;

namespace {

const std::string kPipeline =
    std::string(MIMIC_SOURCE_DIR) + "/tests/hostile/pipelines/images_to_sink.yaml";

void make(const std::string& kind, const fs::path& file, int w, int h, int channels = 3) {
  fs::create_directories(file.parent_path());
  const std::string cmd = std::string(MIMIC_REFERENCE_PYTHON) + " " + MIMIC_SOURCE_DIR +
                          "/tests/hostile/make_images.py " + kind + " " +
                          hostile::quoted(file.string()) + " " + std::to_string(w) + " " +
                          std::to_string(h) + " " + std::to_string(channels);
  const auto r = mimic_test::run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
}

class HostileImages : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = mimic_test::temp_dir("image-files"); }
  void TearDown() override { fs::remove_all(dir_); }
  // `mimic run` of the pipeline on the two cameras' folders.
  mimic_test::CommandResult run(const std::string& extra = {}) {
    return hostile::mimic(
        "run " + kPipeline + " --quiet --plugin-path " MIMIC_TEST_PLUGIN_DIR +
        " --set 'source.paths=" + (dir_ / "cam0").string() + "/*," + (dir_ / "cam1").string() +
        "/*' --set sink.path=" + hostile::quoted((dir_ / "frames.txt").string()) + extra);
  }
  fs::path dir_;
};

TEST_F(HostileImages, FilesOfTheCalibrationsSizeAreRead) {
  for (int i = 0; i < 2; ++i) {
    make("png", dir_ / "cam0" / ("00" + std::to_string(i) + ".png"), 1024, 768);
    make("jpeg", dir_ / "cam1" / ("00" + std::to_string(i) + ".jpg"), 1024, 768);
  }
  const auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(mimic_test::read_file(dir_ / "frames.txt"), "frames 0\nframes 1\nend\n");
}

TEST_F(HostileImages, AnotherSizeThanTheCalibrationIsAnErrorNamingFileAndCamera) {
  for (const auto& [ext, kind] : {std::pair{".png", "png"}, std::pair{".jpg", "jpeg"}}) {
    fs::remove_all(dir_ / "cam0");
    fs::remove_all(dir_ / "cam1");
    make("png", dir_ / "cam0" / "000.png", 1024, 768);
    const fs::path small = dir_ / "cam1" / (std::string("000") + ext);
    make(kind, small, 640, 480);
    // Even when bad frames are skipped: no frame of that camera could ever be used.
    const auto r = run(" --set source.on_bad_frame=skip");
    hostile::expect_refused(
        r, small.string(),
        "camera 1: file " + small.string() +
            " is 640x480, expected 1024x768 (read from its header; not decoded)");
    EXPECT_NE(r.output.find("the image size of the rig calibration 'rig'"), std::string::npos)
        << r.output;
  }
}

TEST_F(HostileImages, DecompressionBombIsRefusedFromItsHeader) {
  const fs::path bomb = dir_ / "cam1" / "000.png";
  make("png", dir_ / "cam0" / "000.png", 1024, 768);
  make("bomb", bomb, 20000, 20000);
  ASSERT_LT(fs::file_size(bomb), 2u << 20);
  const auto r = run();
  hostile::expect_refused(r, bomb.string(),
                          "is 20000x20000, expected 1024x768 (read from its header; not decoded)");
  // Without a calibration to compare with, the pixel cap refuses it, still undecoded.
  const io::LoadedImage loaded = io::load_image(bomb, io::ReadFormat{});
  EXPECT_FALSE(loaded.ok);
  EXPECT_TRUE(loaded.wrong_size);
  EXPECT_NE(loaded.status.find("is 20000x20000, more than the 268435456 pixels an image may have "
                               "(read from its header; not decoded)"),
            std::string::npos)
      << loaded.status;
}

TEST_F(HostileImages, HeaderReaderAgreesWithTheWriter) {
  struct C {
    const char* kind;
    const char* name;
    int w, h, channels;
  };
  for (const C& c : {C{"png", "a.png", 37, 11, 3}, C{"png", "b.png", 5, 300, 1},
                     C{"png", "c.png", 64, 64, 4}, C{"jpeg", "d.jpg", 333, 17, 3},
                     C{"jpeg", "e.jpg", 8, 9, 1}, C{"bomb", "f.png", 70000, 3, 1}}) {
    make(c.kind, dir_ / c.name, c.w, c.h, c.channels);
    const io::ImageHeader h = io::read_image_header(dir_ / c.name);
    EXPECT_EQ(h.width, c.w) << c.name;
    EXPECT_EQ(h.height, c.h) << c.name;
    EXPECT_EQ(h.channels, c.channels) << c.name;
    EXPECT_EQ(h.bit_depth, 8) << c.name;
  }
}

TEST_F(HostileImages, DamagedHeadersAreNamedNotDecoded) {
  make("png", dir_ / "cam0" / "000.png", 1024, 768);
  make("png", dir_ / "full.png", 1024, 768);
  make("jpeg", dir_ / "full.jpg", 1024, 768);
  const std::string png = mimic_test::read_file(dir_ / "full.png");
  const std::string jpg = mimic_test::read_file(dir_ / "full.jpg");
  struct C {
    std::string bytes, fragment;
  };
  std::string bad_type = png;
  bad_type[25] = 5;  // colour type 5 does not exist
  std::string bad_chunk = png;
  bad_chunk[12] = 'X';  // the first chunk is not IHDR
  for (const C& c :
       {C{png.substr(0, 20), "PNG header: cut short"}, C{bad_type, "unknown colour type 5"},
        C{bad_chunk, "first chunk is not a 13-byte IHDR"},
        C{jpg.substr(0, 6), "JPEG header: no frame header"}}) {
    fs::remove_all(dir_ / "cam1");
    fs::create_directories(dir_ / "cam1");
    const fs::path f = dir_ / "cam1" / "000.png";
    std::ofstream(f, std::ios::binary) << c.bytes;
    const auto r = run();
    hostile::expect_refused(r, f.string(), c.fragment);
  }
}

TEST_F(HostileImages, GlobCountMustMatchTheCalibrationsCameras) {
  make("png", dir_ / "cam0" / "000.png", 1024, 768);
  const auto r =
      hostile::mimic("run " + kPipeline + " --quiet --plugin-path " MIMIC_TEST_PLUGIN_DIR +
                     " --set 'source.paths=" + (dir_ / "cam0").string() + "/*'");
  hostile::expect_refused(r, "image_files",
                          "1 glob(s) in 'paths', but the rig calibration 'rig' has 2 cameras");
}

TEST_F(HostileImages, ValidateRefusesAnEmptyPathsLikeRunWould) {
  const auto r = hostile::mimic("validate " + kPipeline + " --plugin-path " MIMIC_TEST_PLUGIN_DIR);
  hostile::expect_refused(r, "images_to_sink.yaml",
                          "parameter 'paths' of stage 'source' (image_files) is empty");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
