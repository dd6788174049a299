// image_files source and image_writer sink through their real plugins, and the
// synthetic_rig plugin end to end: good sequences, our glob, and bad inputs (missing file, corrupt
// PNG, wrong size, wrong channel count) with both on_bad_frame policies.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mimic/image_files/image_io.hpp>
#include <opencv2/imgcodecs.hpp>

#include "mimic/harness.hpp"
#include "mimic/packets/frames.hpp"
#include "mimic/packets/io_event.hpp"
#include "mimic/packets/led_truth.hpp"
#include "mimic/packets/pose.hpp"
#include "mimic/rig_calibration.hpp"
#include "support/command.hpp"

namespace fs = std::filesystem;
using mimic::testing::StageHarness;

using namespace mimic_test;

namespace {

const fs::path kSource(MIMIC_SOURCE_DIR);

// A grey image whose pixels encode camera, frame and position.
cv::Mat grey(int camera, int frame, int w = 64, int h = 48) {
  cv::Mat m(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m.at<uint8_t>(y, x) = static_cast<uint8_t>((x + 3 * y + 40 * camera + 7 * frame) % 256);
  return m;
}

// dir/cam<c>/000<f>.png for 2 cameras x `frames` frames.
void write_sequence(const fs::path& dir, int frames) {
  for (int c = 0; c < 2; ++c) {
    fs::create_directories(dir / ("cam" + std::to_string(c)));
    for (int f = 0; f < frames; ++f)
      cv::imwrite(
          (dir / ("cam" + std::to_string(c)) / ("000" + std::to_string(f) + ".png")).string(),
          grey(c, f));
  }
}

std::string params(const fs::path& dir, const std::string& extra = "") {
  return "{paths: [" + (dir / "cam0/*.png").string() + ", " + (dir / "cam1/*.png").string() +
         "], pixel_format: bayer_rggb8" + extra + "}";
}

std::string run_error(StageHarness& h) {
  try {
    h.run_source();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(ImageFiles, GlobSortsAndMatchesLikeTheShell) {
  const fs::path d = temp_dir("glob");
  for (const char* n : {"b.png", "a.png", "c.txt", ".hidden.png", "a10.png"})
    std::ofstream(d / n) << "x";
  fs::create_directories(d / "sub1");
  fs::create_directories(d / "sub2");
  std::ofstream(d / "sub1/x.png") << "x";
  std::ofstream(d / "sub2/x.png") << "x";
  namespace io = mimic::image_files;
  const auto png = io::glob((d / "*.png").string());
  ASSERT_EQ(png.size(), 3u);
  EXPECT_EQ(png[0].filename(), "a.png");
  EXPECT_EQ(png[1].filename(), "a10.png");
  EXPECT_EQ(png[2].filename(), "b.png");
  EXPECT_EQ(io::glob((d / "?.png").string()).size(), 2u);
  EXPECT_EQ(io::glob((d / "[ab].*").string()).size(), 2u);
  EXPECT_EQ(io::glob((d / "sub*/x.png").string()).size(), 2u);
  EXPECT_EQ(io::glob((d / ".*.png").string()).size(), 1u);
  EXPECT_EQ(io::glob((d / "a.png").string()).size(), 1u);
  EXPECT_TRUE(io::glob((d / "nothing*.png").string()).empty());
  EXPECT_TRUE(io::glob((d / "missing_dir/*.png").string()).empty());
}

TEST(ImageFiles, ReadsASequence) {
  const fs::path d = temp_dir("good");
  write_sequence(d, 4);
  StageHarness h("image_files", params(d, ", fps: 10"));
  EXPECT_EQ(h.run_source(), 5u);
  const auto frames = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(frames.size(), 4u);
  for (int f = 0; f < 4; ++f) {
    EXPECT_EQ(frames[f].frame, f);
    EXPECT_NEAR(frames[f].t_s, 0.1 * f, 1e-12);
    ASSERT_EQ(frames[f].cameras.size(), 2u);
    for (int c = 0; c < 2; ++c) {
      const auto& img = frames[f].cameras[c].image;
      EXPECT_TRUE(frames[f].cameras[c].ok);
      EXPECT_EQ(img.format, mimic::PixelFormat::bayer_rggb8);
      ASSERT_EQ(img.width, 64);
      ASSERT_EQ(img.height, 48);
      const cv::Mat ref = grey(c, f);
      EXPECT_EQ(img.row(17)[33], ref.at<uint8_t>(17, 33));
      EXPECT_EQ(img.row(47)[63], ref.at<uint8_t>(47, 63));
    }
  }
  EXPECT_TRUE(h.warnings().empty());
}

TEST(ImageFiles, ColourFilesAsRgbAndTimestamps) {
  const fs::path d = temp_dir("colour");
  fs::create_directories(d / "cam0");
  cv::Mat bgr(8, 8, CV_8UC3, cv::Scalar(10, 20, 30));  // OpenCV's B, G, R
  cv::imwrite((d / "cam0/0.png").string(), bgr);
  cv::imwrite((d / "cam0/1.png").string(), bgr);
  std::ofstream(d / "times.csv") << "frame,t_s\n0,0.5\n1,0.54\n";
  StageHarness h("image_files",
                 "{paths: [" + (d / "cam0/*.png").string() +
                     "], pixel_format: rgb8, timestamps: " + (d / "times.csv").string() + "}");
  h.run_source();
  const auto frames = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_NEAR(frames[1].t_s, 0.54, 1e-12);
  const uint8_t* p = frames[0].cameras[0].image.row(3) + 3 * 4;
  EXPECT_EQ(p[0], 30);  // R
  EXPECT_EQ(p[1], 20);
  EXPECT_EQ(p[2], 10);
  // A colour file read as a Bayer mosaic is a bad frame.
  StageHarness b("image_files",
                 "{paths: [" + (d / "cam0/*.png").string() + "], pixel_format: bayer_rggb8}");
  const std::string msg = run_error(b);
  EXPECT_NE(msg.find("0.png has 3 channels, expected 1"), std::string::npos) << msg;
  // Bad timestamps name the file and line.
  std::ofstream(d / "bad_times.csv") << "frame,t_s\n0,0.5\n1,zz\n";
  try {
    StageHarness t("image_files", "{paths: [" + (d / "cam0/*.png").string() +
                                      "], pixel_format: rgb8, timestamps: " +
                                      (d / "bad_times.csv").string() + "}");
    t.run_source();
    ADD_FAILURE() << "bad timestamps accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_times.csv:3"), std::string::npos) << e.what();
  }
}

TEST(ImageFiles, BadFramesFailOrSkip) {
  const fs::path d = temp_dir("bad");
  write_sequence(d, 5);
  const fs::path corrupt = d / "cam0/0002.png", small = d / "cam1/0003.png";
  std::ofstream(corrupt, std::ios::trunc) << "\x89PNG\r\n\x1a\n this is not a PNG body";
  cv::imwrite(small.string(), grey(1, 3, 32, 24));
  {
    StageHarness h("image_files", params(d));
    const std::string msg = run_error(h);
    EXPECT_NE(msg.find(corrupt.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("unreadable"), std::string::npos) << msg;
    EXPECT_EQ(h.outputs<mimic::FrameSet>("frames").size(), 2u);  // frames 0 and 1 came out
  }
  {
    StageHarness h("image_files", params(d, ", on_bad_frame: skip"));
    h.run_source();
    const auto frames = h.outputs<mimic::FrameSet>("frames");
    ASSERT_EQ(frames.size(), 5u);  // every slot kept, camera indices stay aligned
    EXPECT_FALSE(frames[2].cameras[0].ok);
    EXPECT_NE(frames[2].cameras[0].status.find(corrupt.string()), std::string::npos);
    EXPECT_TRUE(frames[2].cameras[1].ok);
    EXPECT_FALSE(frames[3].cameras[1].ok);
    EXPECT_NE(frames[3].cameras[1].status.find("is 32x24, expected 64x48"), std::string::npos)
        << frames[3].cameras[1].status;
    EXPECT_TRUE(frames[4].cameras[1].ok);
    ASSERT_FALSE(h.warnings().empty());
    EXPECT_NE(h.warnings().back().find("skipped 2 bad frame(s) of 10"), std::string::npos)
        << h.warnings().back();
  }
  // A missing file: the cameras' file counts differ.
  fs::remove(d / "cam1/0004.png");
  {
    try {
      StageHarness h("image_files", params(d));
      h.run_source();
      ADD_FAILURE() << "missing file accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("camera 1"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("has 4 files, other cameras 5"), std::string::npos)
          << e.what();
    }
    StageHarness h("image_files", params(d, ", on_bad_frame: skip"));
    h.run_source();
    const auto frames = h.outputs<mimic::FrameSet>("frames");
    ASSERT_EQ(frames.size(), 5u);
    EXPECT_FALSE(frames[4].cameras[1].ok);
    EXPECT_NE(frames[4].cameras[1].status.find("no file for frame 4"), std::string::npos);
  }
  // No file at all for a glob is an error under either policy.
  try {
    StageHarness h("image_files",
                   "{paths: [" + (d / "nothing/*.png").string() + "], on_bad_frame: skip}");
    h.run_source();
    ADD_FAILURE() << "empty glob accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no file matches"), std::string::npos) << e.what();
  }
}

TEST(ImageWriter, RoundTripThroughImageFiles) {
  const fs::path d = temp_dir("writer");
  // Frames from the synthetic rig, in both formats, written and read back unchanged.
  for (const std::string format : {"bayer_rggb8", "rgb8"}) {
    StageHarness src(
        "synthetic_rig",
        "{scenario: spray, frame_count: 3, lamp_spots: 1, pixel_format: " + format + "}");
    src.resource("rig", "rig_calibration",
                 "calibration: " + (kSource / "pipelines/rigs/demonstrator.yaml").string());
    src.resource("marker", "marker_model",
                 "file: " + (kSource / "pipelines/markers/dodecahedron20.yaml").string());
    src.run_source();
    const auto frames = src.packets("frames");
    ASSERT_EQ(frames.size(), 3u);
    const fs::path out = d / format;
    StageHarness w("image_writer", "{dir: " + out.string() + "}");
    for (const auto& p : frames) w.push("frames", p);
    w.end();
    ASSERT_TRUE(fs::exists(out / "cam1/000002.png"));
    StageHarness back("image_files", "{paths: [" + (out / "cam0/*.png").string() + ", " +
                                         (out / "cam1/*.png").string() +
                                         "], pixel_format: " + format + "}");
    back.run_source();
    const auto read = back.outputs<mimic::FrameSet>("frames");
    ASSERT_EQ(read.size(), 3u);
    for (size_t f = 0; f < 3; ++f)
      for (size_t c = 0; c < 2; ++c)
        EXPECT_EQ(read[f].cameras[c].image.pixels,
                  frames[f].get<mimic::FrameSet>().cameras[c].image.pixels)
            << format << " frame " << f << " camera " << c;
  }
}

TEST(SyntheticRigPlugin, EmitsFramesTruthAndEvents) {
  const fs::path d = temp_dir("plugin");
  const fs::path written = d / "true_rig.yaml";
  StageHarness h("synthetic_rig",
                 "{scenario: spray, frame_count: 40, write_calibration: " + written.string() + "}");
  h.resource("rig", "rig_calibration",
             "calibration: " + (kSource / "pipelines/rigs/demonstrator-4cam.yaml").string());
  h.resource("marker", "marker_model",
             "file: " + (kSource / "pipelines/markers/dodecahedron20.yaml").string());
  EXPECT_EQ(h.run_source(), 41u);
  const auto frames = h.outputs<mimic::FrameSet>("frames");
  const auto truth = h.outputs<mimic::MarkerPose>("truth");
  const auto leds = h.outputs<mimic::LedTruth>("led_truth");
  ASSERT_EQ(frames.size(), 40u);
  ASSERT_EQ(truth.size(), 40u);
  ASSERT_EQ(leds.size(), 40u);
  EXPECT_EQ(frames[0].cameras.size(), 4u);
  EXPECT_EQ(leds[39].cameras.size(), 4u);
  EXPECT_EQ(leds[39].cameras[0].size(), 20u);
  EXPECT_EQ(truth[5].status, mimic::PoseStatus::ok);
  EXPECT_NEAR(frames[25].t_s, 1.0, 1e-12);
  // The first spray-on event comes at 1.1 s, within the 40 frames (1.56 s).
  const auto io = h.outputs<mimic::IoEvent>("io");
  ASSERT_EQ(io.size(), 1u);
  EXPECT_EQ(io[0].signal, "spray");
  EXPECT_EQ(io[0].value, 1.0);
  // The calibration written is the one rendered with.
  const auto rig = mimic::read_rig_calibration(written);
  const auto ref = mimic::read_rig_calibration(kSource / "pipelines/rigs/demonstrator-4cam.yaml");
  ASSERT_EQ(rig.cameras.size(), 4u);
  EXPECT_LT((rig.cameras[3].K - ref.cameras[3].K).norm(), 1e-9);
  EXPECT_LT((rig.cameras[3].t - ref.cameras[3].t).norm(), 1e-9);
  // Bad parameters are clear errors.
  EXPECT_ANY_THROW(StageHarness("synthetic_rig", "{scenario: walk}"));
  StageHarness csv("synthetic_rig", "{scenario: csv}");
  csv.resource("rig", "rig_calibration",
               "calibration: " + (kSource / "pipelines/rigs/demonstrator.yaml").string());
  csv.resource("marker", "marker_model",
               "file: " + (kSource / "pipelines/markers/dodecahedron20.yaml").string());
  try {
    csv.run_source();
    ADD_FAILURE() << "csv scenario without poses accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("poses"), std::string::npos) << e.what();
  }
}

// The files say what they hold: colour files come out as rgb8, 1-channel files as raw Bayer in
// the pattern parameter, without a pixel_format; a parameter contradicting a file names it.
TEST(ImageFiles, FormatFromTheFile) {
  const fs::path d = temp_dir("auto");
  fs::create_directories(d / "colour");
  fs::create_directories(d / "raw");
  cv::Mat bgr(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));  // OpenCV's B, G, R
  cv::imwrite((d / "colour/0.png").string(), bgr);
  // An RGGB mosaic of the colour (R 200, G 100, B 30): R at even rows and columns.
  cv::Mat raw(6, 8, CV_8UC1);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x)
      raw.at<uint8_t>(y, x) = (y % 2 == 0 && x % 2 == 0)   ? 200
                              : (y % 2 == 1 && x % 2 == 1) ? 30
                                                           : 100;
  cv::imwrite((d / "raw/0.png").string(), raw);
  {
    StageHarness h("image_files", "{paths: [" + (d / "colour/*.png").string() + ", " +
                                      (d / "raw/*.png").string() + "]}");
    h.run_source();
    const auto frames = h.outputs<mimic::FrameSet>("frames");
    ASSERT_EQ(frames.size(), 1u);
    const auto& c = frames[0].cameras[0].image;
    EXPECT_EQ(c.format, mimic::PixelFormat::rgb8);
    EXPECT_EQ(c.row(2)[3 * 5 + 0], 30);  // R
    EXPECT_EQ(c.row(2)[3 * 5 + 2], 10);  // B
    const auto& b = frames[0].cameras[1].image;
    EXPECT_EQ(b.format, mimic::PixelFormat::bayer_rggb8);
    EXPECT_EQ(b.row(2)[4], 200);
    EXPECT_EQ(b.row(3)[5], 30);
  }
  {
    // The same mosaic declared BGGR: demosaiced to rgb8, red and blue swapped against RGGB.
    StageHarness h("image_files",
                   "{paths: [" + (d / "raw/*.png").string() + "], bayer_pattern: bggr}");
    h.run_source();
    const auto frames = h.outputs<mimic::FrameSet>("frames");
    ASSERT_EQ(frames.size(), 1u);
    const auto& im = frames[0].cameras[0].image;
    EXPECT_EQ(im.format, mimic::PixelFormat::rgb8);
    EXPECT_EQ(im.row(3)[3 * 4 + 0], 30);  // what RGGB calls blue is red in BGGR
    EXPECT_EQ(im.row(3)[3 * 4 + 2], 200);
    EXPECT_EQ(im.row(3)[3 * 4 + 1], 100);
  }
  // rgb8 on a 1-channel file and bayer_rggb8 on a colour file are errors naming the file, also
  // with on_bad_frame: skip (a wrong parameter, not a bad frame).
  for (const std::string& p : {std::string("{paths: [") + (d / "raw/*.png").string() +
                                   "], pixel_format: rgb8, on_bad_frame: skip}",
                               std::string("{paths: [") + (d / "colour/*.png").string() +
                                   "], pixel_format: bayer_rggb8, on_bad_frame: skip}"}) {
    StageHarness h("image_files", p);
    const std::string msg = run_error(h);
    EXPECT_NE(msg.find("0.png"), std::string::npos) << msg;
    EXPECT_NE(msg.find("channel"), std::string::npos) << msg;
  }
  // Contradicting parameters are refused before a file is read.
  try {
    StageHarness h("image_files", "{paths: [" + (d / "raw/*.png").string() +
                                      "], pixel_format: bayer_rggb8, bayer_pattern: grbg}");
    h.run_source();
    ADD_FAILURE() << "bayer_rggb8 with grbg accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("contradicts"), std::string::npos) << e.what();
  }
  // Cameras of different image sizes: one rig calibration has one size.
  fs::create_directories(d / "small");
  cv::imwrite((d / "small/0.png").string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
  StageHarness h("image_files", "{paths: [" + (d / "colour/*.png").string() + ", " +
                                    (d / "small/*.png").string() + "]}");
  const std::string msg = run_error(h);
  EXPECT_NE(msg.find("small/0.png is 4x4, expected 8x6"), std::string::npos) << msg;
}

TEST(ImageFiles, DecodedFormatFollowsTheRequestElseTheFile) {
  namespace io = mimic::image_files;
  using mimic::PixelFormat;
  const io::ReadFormat rggb_auto{std::nullopt, io::BayerPattern::rggb};
  const io::ReadFormat gbrg_auto{std::nullopt, io::BayerPattern::gbrg};
  EXPECT_EQ(io::decoded_format(rggb_auto, 1), PixelFormat::bayer_rggb8);  // passed on raw
  EXPECT_EQ(io::decoded_format(gbrg_auto, 1), PixelFormat::rgb8);         // demosaiced
  EXPECT_EQ(io::decoded_format(rggb_auto, 3), PixelFormat::rgb8);
  EXPECT_EQ(io::decoded_format(gbrg_auto, 4), PixelFormat::rgb8);
  for (const auto f : {PixelFormat::mono8, PixelFormat::bgr8, PixelFormat::rgb8})
    for (int ch : {1, 3})
      EXPECT_EQ(io::decoded_format(io::ReadFormat{f, io::BayerPattern::rggb}, ch), f);
}
