// The Bayer-read-as-mono check against pictures rendered by OpenCV and numpy
// (make_mosaic_images.py): raw mosaics of a colour scene are recognised whatever their pattern,
// OpenCV's grey conversion of the same scene and a dark frame are not; and image_files, through
// its real plugin, warns for mosaic files read as mono8 and stays quiet for grey ones.
#include <gtest/gtest.h>

#include <filesystem>
#include <mimic/harness.hpp>
#include <mimic/mosaic_check.hpp>
#include <mimic/packets/frames.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/command.hpp"

namespace fs = std::filesystem;

namespace {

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
  for (const char* f : {"mosaic_rggb.png", "mosaic_bggr.png", "board_mosaic.png"}) {
    const auto e = evidence(d / f);
    EXPECT_TRUE(e.looks_like_mosaic)
        << f << ": " << e.ratio_x << " " << e.ratio_y << " " << e.samples;
  }
  for (const char* f : {"grey.png", "board_grey.png", "dark.png"}) {
    const auto e = evidence(d / f);
    EXPECT_FALSE(e.looks_like_mosaic)
        << f << ": " << e.ratio_x << " " << e.ratio_y << " " << e.samples;
  }
  EXPECT_LT(evidence(d / "dark.png").samples, mimic::kMosaicMinSamples);
}

INSTANTIATE_TEST_SUITE_P(Seeds, MosaicCheck, ::testing::Values(1, 2, 3));

TEST(MosaicCheck, TinyOrEmptyFramesGiveNoVerdict) {
  const uint8_t px[4] = {200, 0, 0, 200};
  EXPECT_FALSE(mimic::mosaic_evidence(px, 2, 2, 2).looks_like_mosaic);
  EXPECT_FALSE(mimic::mosaic_evidence(nullptr, 0, 0, 0).looks_like_mosaic);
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
