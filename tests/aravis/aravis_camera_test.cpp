// aravis_camera through its real .so, against Aravis's simulated GigE camera (device id Fake_1;
// every opening is an independent simulated camera). The simulator fills its images with a
// diagonal ramp (x + y + frame id) % 255 scaled by 1 + gain + log10(exposure_us / 10000), which
// gives an independent check of the pixels.
#include <arv.h>
#include <gtest/gtest.h>

#include <mimic/harness.hpp>
#include <mimic/packets/frames.hpp>
#include <vector>

namespace {

using mimic::testing::StageHarness;

std::string run_error(StageHarness& h) {
  try {
    h.run_source(1000);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(AravisCamera, SoftwareTriggerDeliversConfiguredFramesUntilMaxFrames) {
  StageHarness h("aravis_camera",
                 "{cameras: [Fake_1], trigger: software, width: 1024, height: 768, "
                 "pixel_format: bayer_rggb8, max_frames: 5, fps: 25}");
  EXPECT_EQ(h.run_source(100), 6u);  // five sets, then the end of the stream
  EXPECT_FALSE(h.produce());
  auto sets = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(sets.size(), 5u);
  for (size_t i = 0; i < sets.size(); ++i) {
    ASSERT_EQ(sets[i].cameras.size(), 1u);
    const auto& cam = sets[i].cameras[0];
    ASSERT_TRUE(cam.ok) << cam.status;
    EXPECT_EQ(cam.image.width, 1024);
    EXPECT_EQ(cam.image.height, 768);
    EXPECT_EQ(cam.image.format, mimic::PixelFormat::bayer_rggb8);
    EXPECT_EQ(cam.image.pixels.size(), 1024u * 768u);
    if (i > 0) {
      EXPECT_GT(sets[i].t_s, sets[i - 1].t_s);
      EXPECT_GT(sets[i].frame, sets[i - 1].frame);
    }
  }
  EXPECT_EQ(sets[0].t_s, 0.0);
  EXPECT_EQ(sets[0].frame, 0);
  // The packet carries the set's frame index and time.
  EXPECT_EQ(h.packets("frames")[4].frame(), sets[4].frame);
}

TEST(AravisCamera, Mono8PixelsAreTheSimulatorsRamp) {
  // exposure 10 ms and gain 0 dB: scale 1, so pixel(x, y) = (x + y + frame id) % 255.
  StageHarness h("aravis_camera",
                 "{cameras: [Fake_1], trigger: software, width: 320, height: 240, "
                 "pixel_format: mono8, exposure_s: 0.01, gain_db: 0, max_frames: 2}");
  h.run_source(10);
  auto sets = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(sets.size(), 2u);
  for (const auto& s : sets) {
    const auto& img = s.cameras.at(0).image;
    ASSERT_TRUE(s.cameras[0].ok) << s.cameras[0].status;
    ASSERT_EQ(img.width, 320);
    ASSERT_EQ(img.stride_bytes, 320);
    const int id = img.row(0)[0];
    int wrong = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) wrong += img.row(y)[x] != (x + y + id) % 255;
    EXPECT_EQ(wrong, 0);
  }
}

TEST(AravisCamera, Rgb8HasThreeBytesPerPixel) {
  StageHarness h("aravis_camera",
                 "{fake: true, camera_count: 1, trigger: software, width: 64, height: 48, "
                 "pixel_format: rgb8, max_frames: 1}");
  h.run_source(10);
  auto sets = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(sets.size(), 1u);
  const auto& img = sets[0].cameras.at(0).image;
  EXPECT_EQ(img.format, mimic::PixelFormat::rgb8);
  EXPECT_EQ(img.stride_bytes, 64 * 3);
  EXPECT_EQ(img.pixels.size(), 64u * 48u * 3u);
}

TEST(AravisCamera, TwoCamerasEverySlotKeptAndEveryLossReported) {
  StageHarness h("aravis_camera",
                 "{fake: true, camera_count: 2, trigger: software, width: 256, height: 192, "
                 "max_frames: 6, sync_tolerance_s: 0.015, max_consecutive_lost: 0}");
  h.run_source(100);
  auto sets = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(sets.size(), 6u);
  int lost[2] = {0, 0}, both = 0;
  for (const auto& s : sets) {
    ASSERT_EQ(s.cameras.size(), 2u);
    for (int c = 0; c < 2; ++c)
      if (!s.cameras[c].ok) {
        ++lost[c];
        expect_contains(s.cameras[c].status, "camera 'Fake_1'");
      }
    both += s.cameras[0].ok && s.cameras[1].ok;
  }
  h.end();
  // Never silently dropped: the first five losses of a camera one by one, all of them in the
  // end-of-run report.
  for (int c = 0; c < 2; ++c) {
    const std::string who = "(index " + std::to_string(c) + ")";
    int warned = 0;
    bool reported = lost[c] == 0;
    for (const auto& w : h.warnings()) {
      warned += w.find("frame lost") != std::string::npos && w.find(who) != std::string::npos;
      reported |=
          w.find(who + ": " + std::to_string(lost[c]) + " of 6 frames lost") != std::string::npos;
    }
    EXPECT_EQ(warned, std::min(lost[c], 5)) << "camera " << c;
    EXPECT_TRUE(reported) << "camera " << c;
  }
  EXPECT_GT(both, 0);
}

TEST(AravisCamera, FasterCameraQueueIsBoundedAndReported) {
  // The simulator fires at 200 Hz but sets are taken at 25 Hz: its queue must not grow forever.
  StageHarness h("aravis_camera",
                 "{cameras: [Fake_1], trigger: software, fake_trigger_hz: 200, width: 64, "
                 "height: 48, buffer_count: 4, max_frames: 10}");
  EXPECT_EQ(h.run_source(100), 11u);
  EXPECT_EQ(h.packets("frames").size(), 10u);
  int discarded = 0;
  for (const auto& w : h.warnings())
    discarded += w.find("oldest queued frame discarded") != std::string::npos;
  EXPECT_GT(discarded, 0);
}

TEST(AravisCamera, HardwareTriggerFromTheSimulatedLine) {
  // The simulator's trigger line fires at fps (fake_trigger_hz defaults to it).
  StageHarness h("aravis_camera",
                 "{cameras: [Fake_1], trigger: hardware, trigger_source: Line0, width: 128, "
                 "height: 96, max_frames: 4, fps: 25, timeout_s: 1.0}");
  h.run_source(100);
  auto sets = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(sets.size(), 4u);
  for (size_t i = 0; i < sets.size(); ++i) {
    EXPECT_TRUE(sets[i].cameras.at(0).ok) << sets[i].cameras[0].status;
    if (i > 0) {
      EXPECT_GT(sets[i].t_s, sets[i - 1].t_s);
    }
  }
}

TEST(AravisCamera, FreeRun) {
  StageHarness h("aravis_camera",
                 "{cameras: [Fake_1], trigger: free_run, width: 64, height: 64, fps: 50, "
                 "max_frames: 3, sync_tolerance_s: 0.005}");
  h.run_source(100);
  auto sets = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_TRUE(sets[2].cameras.at(0).ok) << sets[2].cameras[0].status;
  EXPECT_GT(sets[2].t_s, sets[1].t_s);
}

TEST(AravisCamera, NoTriggerGivesLostFramesThenAClearError) {
  // The simulated line fires every 2 s but each wait lasts 0.1 s: frames are lost (slots kept,
  // status says why), and after three in a row the source stops with an error, not a spin.
  StageHarness h("aravis_camera",
                 "{cameras: [Fake_1], trigger: hardware, trigger_source: Line0, "
                 "fake_trigger_hz: 0.5, width: 64, height: 64, timeout_s: 0.1, "
                 "max_consecutive_lost: 3}");
  const std::string err = run_error(h);
  expect_contains(err, "camera 'Fake_1' (index 0) lost 3 frames in a row");
  expect_contains(err, "synchronisation device");
  auto sets = h.outputs<mimic::FrameSet>("frames");
  ASSERT_GE(sets.size(), 3u);
  for (size_t i = sets.size() - 3; i < sets.size(); ++i) {
    const auto& c = sets[i].cameras.at(0);
    EXPECT_FALSE(c.ok);
    expect_contains(c.status, "no frame within timeout_s 0.1 s");
    if (i > 0) {
      EXPECT_GT(sets[i].frame, sets[i - 1].frame);
    }
  }
  int warned = 0;
  for (const auto& w : h.warnings()) warned += w.find("frame lost") != std::string::npos;
  EXPECT_GE(warned, 3);
}

// The stop request ending a wait that no frame can end needs a camera whose trigger never fires,
// which the in-process simulator cannot be: tests/live (GigeCamera.StopRequestEndsALongWait).

TEST(AravisCamera, MissingCameraIsNamed) {
  StageHarness h("aravis_camera", "{cameras: [Fake_1, NoSuch-Camera-42], trigger: software}");
  const std::string err = run_error(h);
  expect_contains(err, "camera 'NoSuch-Camera-42' not found");
}

// Only Aravis's in-process simulator is looked at (the plugin shares this process's Aravis), so
// that cameras on the network - a cell's, or another test's fake GigE cameras - cannot be found.
TEST(AravisCamera, NoCameraFound) {
  std::vector<std::string> disabled;
  for (unsigned i = 0; i < arv_get_n_interfaces(); ++i)
    if (std::string(arv_get_interface_id(i)) != "Fake") disabled.push_back(arv_get_interface_id(i));
  for (const auto& id : disabled) arv_disable_interface(id.c_str());
  arv_update_device_list();
  for (unsigned i = 0; i < arv_get_n_devices(); ++i)
    EXPECT_EQ(std::string(arv_get_device_id(i)).rfind("Fake", 0), 0u) << arv_get_device_id(i);
  StageHarness h("aravis_camera", "{trigger: software}");
  expect_contains(run_error(h), "no camera found");
  for (const auto& id : disabled) arv_enable_interface(id.c_str());
}

TEST(AravisCamera, MissingFeaturesAndRangesAreNamed) {
  {
    StageHarness h("aravis_camera", "{cameras: [Fake_1], trigger: hardware}");  // Line1
    const std::string err = run_error(h);
    expect_contains(err, "camera 'Fake_1' (index 0) has no trigger source 'Line1'");
    expect_contains(err, "Line0");
  }
  {
    StageHarness h("aravis_camera", "{cameras: [Fake_1], trigger: software, gain_db: 50}");
    expect_contains(run_error(h), "gain 50 dB is outside the camera's range");
  }
  {
    // The simulator's exposure range is [10 us, 10 s].
    StageHarness h("aravis_camera", "{cameras: [Fake_1], trigger: software, exposure_s: 5e-6}");
    expect_contains(run_error(h), "camera 'Fake_1' (index 0): exposure time 5e-06 s is outside");
  }
  {
    StageHarness h("aravis_camera", "{cameras: [Fake_1], fps: 25, sync_tolerance_s: 0.03}");
    expect_contains(run_error(h), "must be below half the frame period");
  }
}

}  // namespace
