// The Bayer-read-as-mono check against pictures rendered by OpenCV and numpy
// (make_mosaic_images.py): raw mosaics of a colour scene are recognised whatever their pattern,
// OpenCV's grey conversion of the same scene and a dark frame are not; so are the synthetic rig's
// marker frames (Bayer yes, OpenCV's grey of its colour render no); and image_files, through
// its real plugin, warns for mosaic files read as mono8 and stays quiet for grey ones.
#include <gtest/gtest.h>

#include <filesystem>
#include <mimic/harness.hpp>
#include <mimic/marker_model.hpp>
#include <mimic/mosaic_check.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/packets/led_truth.hpp>
#include <mimic/rig_calibration.hpp>
#include <mimic/synthetic_rig/render.hpp>
#include <mimic/synthetic_rig/scenario.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/command.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kSource(MIMIC_SOURCE_DIR);

// Rendered once per seed into a fresh folder.
fs::path rendered(int seed) {
  const fs::path d = mimic_test::temp_dir("mosaic-" + std::to_string(seed));
  const std::string cmd = std::string(MIMIC_REFERENCE_PYTHON) + " " + MIMIC_SOURCE_DIR +
                          "/tests/sim/make_mosaic_images.py " + d.string() + " " +
                          std::to_string(seed);
  const auto r = mimic_test::run_command(cmd);
  EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
  return d;
}

mimic::MosaicEvidence evidence(const fs::path& file) {
  const cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(m.type(), CV_8UC1) << file;
  return mimic::mosaic_evidence(m.data, m.cols, m.rows, static_cast<int>(m.step));
}

class MosaicCheck : public ::testing::TestWithParam<int> {};

TEST_P(MosaicCheck, RawMosaicsAreRecognisedGreyAndDarkFramesAreNot) {
  const fs::path d = rendered(GetParam());
  for (const char* f :
       {"mosaic_rggb.png", "mosaic_bggr.png", "small_mosaic.png", "board_mosaic.png"}) {
    const auto e = evidence(d / f);
    EXPECT_TRUE(e.looks_like_mosaic) << f << ": ratio " << e.ratio << ", " << e.cells << " cells";
  }
  for (const char* f : {"grey.png", "small_grey.png", "board_grey.png", "dark.png"}) {
    const auto e = evidence(d / f);
    EXPECT_FALSE(e.looks_like_mosaic) << f << ": ratio " << e.ratio << ", " << e.cells << " cells";
  }
  EXPECT_LT(evidence(d / "dark.png").cells, mimic::kMosaicMinCells);
}

INSTANTIATE_TEST_SUITE_P(Seeds, MosaicCheck, ::testing::Values(1, 2, 3));

// The synthetic rig's marker frames (small LEDs on black, as the cameras see them): its Bayer
// renders read as mono8 are flagged, its colour renders made grey by OpenCV are not.
TEST(MosaicCheck, SyntheticRigMarkerFrames) {
  const auto rig = mimic::read_rig_calibration(kSource / "pipelines/rigs/demonstrator.yaml");
  const auto marker = mimic::read_marker_model(kSource / "pipelines/markers/dodecahedron20.yaml");
  const auto sc = mimic::sim::make_scenario("spray", mimic::sim::ScenarioOptions{});
  for (const auto format : {mimic::PixelFormat::bayer_rggb8, mimic::PixelFormat::rgb8}) {
    mimic::sim::RenderConfig cfg;
    cfg.format = format;
    cfg.seed = 11;
    mimic::sim::Renderer r(rig, marker, cfg);
    for (size_t k = 0; k < 4; ++k) {
      const size_t i = (k * 211 + 40) % sc.frame_t_s.size();
      mimic::FrameSet fs;
      mimic::LedTruth truth;
      r.render(sc.frame_index[i], sc.frame_t_s[i], sc.pose_at(sc.frame_t_s[i]), {}, -1, fs, truth);
      for (const auto& cam : fs.cameras) {
        const mimic::Image& im = cam.image;
        cv::Mat grey;
        if (format == mimic::PixelFormat::rgb8)
          cv::cvtColor(cv::Mat(im.height, im.width, CV_8UC3, const_cast<uint8_t*>(im.pixels.data()),
                               im.stride_bytes),
                       grey, cv::COLOR_RGB2GRAY);
        else
          grey = cv::Mat(im.height, im.width, CV_8UC1, const_cast<uint8_t*>(im.pixels.data()),
                         im.stride_bytes);
        const auto e =
            mimic::mosaic_evidence(grey.data, grey.cols, grey.rows, static_cast<int>(grey.step));
        EXPECT_EQ(e.looks_like_mosaic, format == mimic::PixelFormat::bayer_rggb8)
            << to_string(format) << " frame " << i << ": ratio " << e.ratio << ", " << e.cells
            << " cells";
      }
    }
  }
}

TEST(MosaicCheck, TinyOrEmptyFramesGiveNoVerdict) {
  const uint8_t px[4] = {200, 0, 0, 200};
  EXPECT_FALSE(mimic::mosaic_evidence(px, 2, 2, 2).looks_like_mosaic);
  EXPECT_FALSE(mimic::mosaic_evidence(nullptr, 0, 0, 0).looks_like_mosaic);
}

mimic::Image image_of(const fs::path& file, mimic::PixelFormat format) {
  const cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  mimic::Image img;
  img.width = m.cols;
  img.height = m.rows;
  img.format = format;
  img.stride_bytes = static_cast<int>(m.step);
  img.pixels.assign(m.data, m.data + m.step * m.rows);
  return img;
}

TEST(MosaicWatch, WarnsOncePerCameraAndOnlyForMono) {
  const fs::path d = rendered(5);
  const auto mosaic = image_of(d / "mosaic_bggr.png", mimic::PixelFormat::mono8);
  const auto dark = image_of(d / "dark.png", mimic::PixelFormat::mono8);
  const auto grey = image_of(d / "board_grey.png", mimic::PixelFormat::mono8);
  mimic::MosaicWatch w;
  // Camera 0: dark frames decide nothing, the first bright mosaic is reported, then no more.
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(w.check(0, dark));
  const auto e = w.check(0, mosaic);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->looks_like_mosaic);
  EXPECT_FALSE(w.check(0, mosaic));
  // Camera 1: a bright grey frame decides "not a mosaic"; later mosaics are not looked at.
  EXPECT_FALSE(w.check(1, grey));
  EXPECT_FALSE(w.check(1, mosaic));
  // Camera 2: after kMosaicFramesChecked dark frames it stops looking.
  for (int i = 0; i < mimic::kMosaicFramesChecked; ++i) EXPECT_FALSE(w.check(2, dark));
  EXPECT_FALSE(w.check(2, mosaic));
  // The same pixels declared bayer_rggb8 are what they say.
  auto raw = mosaic;
  raw.format = mimic::PixelFormat::bayer_rggb8;
  EXPECT_FALSE(w.check(3, raw));
  EXPECT_TRUE(w.check(3, mosaic));
}

std::vector<std::string> mosaic_warnings(const mimic::testing::StageHarness& h) {
  std::vector<std::string> w;
  for (const auto& s : h.warnings())
    if (s.find("looks like a raw Bayer mosaic read as mono8") != std::string::npos) w.push_back(s);
  return w;
}

TEST(MosaicCheck, ImageFilesWarnsOncePerCameraForMosaicsReadAsMono) {
  const fs::path d = rendered(4);
  const fs::path cam0 = d / "cam0", cam1 = d / "cam1";
  fs::create_directories(cam0);
  fs::create_directories(cam1);
  for (int f = 0; f < 3; ++f) {
    fs::copy_file(d / "mosaic_rggb.png", cam0 / ("00" + std::to_string(f) + ".png"));
    fs::copy_file(d / "grey.png", cam1 / ("00" + std::to_string(f) + ".png"));
  }
  mimic::testing::StageHarness h("image_files", "{paths: [" + (cam0 / "*.png").string() + ", " +
                                                    (cam1 / "*.png").string() +
                                                    "], pixel_format: mono8}");
  h.run_source();
  ASSERT_EQ(h.outputs<mimic::FrameSet>("frames").size(), 3u);
  const auto w = mosaic_warnings(h);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("camera 0"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find((cam0 / "000.png").string()), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("pixel_format: auto"), std::string::npos) << w[0];

  // Read as the mosaic it is, nothing to warn about.
  mimic::testing::StageHarness raw("image_files", "{paths: [" + (cam0 / "*.png").string() + "]}");
  raw.run_source();
  EXPECT_TRUE(mosaic_warnings(raw).empty());
}

}  // namespace
