// frame_sync: pixel-format codes, checked buffer copies, clock mapping and timestamp grouping,
// on plain data with known truth.
#include "mimic/aravis_camera/frame_sync.hpp"

#include <arv.h>
#include <gtest/gtest.h>

#include <random>

namespace ma = mimic::aravis;

namespace {

TEST(AravisFormats, CodesAreAravisPixelFormats) {
  // The independent reference: Aravis's own PFNC constants.
  EXPECT_EQ(ma::pixel_format_info(mimic::PixelFormat::bayer_rggb8).pfnc,
            static_cast<uint32_t>(ARV_PIXEL_FORMAT_BAYER_RG_8));
  EXPECT_EQ(ma::pixel_format_info(mimic::PixelFormat::mono8).pfnc,
            static_cast<uint32_t>(ARV_PIXEL_FORMAT_MONO_8));
  EXPECT_EQ(ma::pixel_format_info(mimic::PixelFormat::rgb8).pfnc,
            static_cast<uint32_t>(ARV_PIXEL_FORMAT_RGB_8_PACKED));
  EXPECT_EQ(ma::pixel_format_from_param("bayer_rggb8"), mimic::PixelFormat::bayer_rggb8);
  EXPECT_EQ(ma::pixel_format_from_param("rgb8"), mimic::PixelFormat::rgb8);
  EXPECT_THROW(ma::pixel_format_from_param("bgr8"), std::invalid_argument);
}

TEST(AravisCopy, DropsRowPaddingAndKeepsPixels) {
  const int w = 5, h = 3, pad = 3;
  std::vector<uint8_t> data((w * 3 + pad) * h, 0xEE);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w * 3; ++x) data[y * (w * 3 + pad) + x] = static_cast<uint8_t>(10 * y + x);
  ma::RawBuffer b{data.data(), data.size(), w, h, pad, 0x02180014u};
  mimic::Image img = ma::copy_checked(b, w, h, mimic::PixelFormat::rgb8, "cam-A");
  ASSERT_EQ(img.stride_bytes, w * 3);
  ASSERT_EQ(img.pixels.size(), static_cast<size_t>(w * 3 * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w * 3; ++x) EXPECT_EQ(img.row(y)[x], 10 * y + x) << x << "," << y;
}

TEST(AravisCopy, WrongSizeFormatOrDimensionsNameTheCamera) {
  std::vector<uint8_t> data(16 * 8, 0);
  ma::RawBuffer ok{data.data(), data.size(), 16, 8, 0, 0x01080009u};
  EXPECT_NO_THROW(ma::copy_checked(ok, 16, 8, mimic::PixelFormat::bayer_rggb8, "cam-B"));
  auto expect_error = [](ma::RawBuffer b, const std::string& part) {
    try {
      ma::copy_checked(b, 16, 8, mimic::PixelFormat::bayer_rggb8, "cam-B");
      ADD_FAILURE() << "accepted a bad buffer";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("camera 'cam-B'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  ma::RawBuffer small = ok;
  small.size_bytes = 16 * 8 - 1;
  expect_error(small, "127 bytes");
  ma::RawBuffer mono = ok;
  mono.pfnc = 0x01080001u;
  expect_error(mono, "Mono8 buffer");
  ma::RawBuffer narrow = ok;
  narrow.width = 8;
  expect_error(narrow, "8x8");
  ma::RawBuffer null = ok;
  null.data = nullptr;
  expect_error(null, "configured");
}

TEST(AravisClock, MinimumDelayRecoversTheOffset) {
  // Two cameras whose counters started at different times see the same triggers; transfer
  // delays are random but at least 2 ms, and each camera has one minimum-delay frame.
  const int64_t offset_a = 1'000'000'000'000, offset_b = -55'000'000'000;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int64_t> extra(0, 8'000'000);
  ma::ClockMap a, b;
  for (int k = 0; k < 40; ++k) {
    const int64_t trigger_host = 5'000'000'000 + k * 40'000'000;
    const int64_t da = k == 3 ? 0 : extra(rng), db = k == 5 ? 0 : extra(rng);
    const int64_t ta = a.to_host_ns(trigger_host - offset_a, trigger_host + 2'000'000 + da);
    const int64_t tb = b.to_host_ns(trigger_host - offset_b, trigger_host + 2'000'000 + db);
    if (k >= 5) {  // both have seen their least-delayed frame
      EXPECT_EQ(ta, trigger_host + 2'000'000) << k;
      EXPECT_EQ(tb, trigger_host + 2'000'000) << k;
    }
  }
  ma::ClockMap none;
  EXPECT_EQ(none.to_host_ns(0, 123456789), 123456789);  // no device timestamp: host time
}

ma::PendingFrame at(double t_s) {
  ma::PendingFrame f;
  f.t_host_ns = static_cast<int64_t>(std::llround(t_s * 1e9));
  return f;
}

TEST(AravisGrouper, GroupsByTriggerAndReportsAMissedTrigger) {
  ma::FrameGrouper g(2, 0.010);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  // Camera 1 misses trigger 3; the rest arrive in camera order.
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(g.add(0, at(1.0 + 0.04 * k + jitter(rng))));
    if (k != 3) {
      ASSERT_TRUE(g.add(1, at(1.0 + 0.04 * k + jitter(rng))));
    }
  }
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(g.any());
    ma::Group set = g.take();
    EXPECT_NEAR(set.t_host_ns * 1e-9, 1.0 + 0.04 * k, 0.0021) << k;
    ASSERT_TRUE(set.slots[0].has_value()) << k;
    if (k == 3) {
      EXPECT_FALSE(set.slots[1].has_value());
      ASSERT_TRUE(set.next_frame_after_s[1].has_value());
      EXPECT_NEAR(*set.next_frame_after_s[1], 0.04, 0.0041);
    } else {
      EXPECT_TRUE(set.slots[1].has_value()) << k;
    }
  }
  EXPECT_FALSE(g.any());
  // A frame of an emitted set arriving late is refused; the next trigger's is accepted.
  EXPECT_FALSE(g.add(1, at(1.0 + 0.04 * 5 + 0.001)));
  EXPECT_TRUE(g.add(1, at(1.0 + 0.04 * 6)));
  ma::Group last = g.take();
  EXPECT_FALSE(last.slots[0].has_value());
  EXPECT_FALSE(last.next_frame_after_s[0].has_value());  // nothing queued at all
  EXPECT_THROW(g.take(), std::logic_error);
}

TEST(AravisGrouper, LaterCameraFirstStillGroups) {
  // Camera 1's frame of trigger 0 is queued before camera 0's: order of arrival does not matter.
  ma::FrameGrouper g(3, 0.005);
  ASSERT_TRUE(g.add(1, at(0.003)));
  ASSERT_TRUE(g.add(2, at(0.041)));  // camera 2 missed trigger 0
  ASSERT_TRUE(g.add(0, at(0.001)));
  ma::Group s = g.take();
  EXPECT_TRUE(s.slots[0] && s.slots[1]);
  EXPECT_FALSE(s.slots[2]);
  EXPECT_EQ(s.t_host_ns, 2'000'000);  // mean of 1 and 3 ms
  EXPECT_FALSE(g.add(1, at(0.002)));  // out of order / stale
}

TEST(AravisFrameIndex, TriggerCountAtFpsStrictlyIncreasing) {
  EXPECT_EQ(ma::frame_index(0.0, 25, -1), 0);
  EXPECT_EQ(ma::frame_index(0.119, 25, 0), 3);  // trigger 1 and 2 lost by every camera
  EXPECT_EQ(ma::frame_index(0.121, 25, 3), 4);  // jitter never repeats an index
}

}  // namespace
