// led_blobs against the usual OpenCV pipeline on the same rendered 1024x768 frames (synthetic rig,
// spray demonstration, thesis demonstrator rig), Bayer RGGB and RGB. The goal: <= 0.3 ms per
// frame on one core and >= 5x faster than OpenCV.
//
// The OpenCV reference does the same job the usual way: (Bayer: cvtColor BayerBG2BGR, i.e. RGGB)
// cvtColor BGR2HSV_FULL, threshold of V = max(R, G, B) (a pixel with any channel over the
// threshold), connectedComponentsWithStats (8-connected), area limits, then per cluster moments of
// V in the cluster for the intensity-weighted centroid and the mean hue. After the benchmarks the
// program prints the median time per frame of each and the ratio, and checks that both found the
// same blobs (count, and centroids within 0.5 px).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "mimic/led_blobs/led_blobs.hpp"
#include "mimic/marker_model.hpp"
#include "mimic/rig_calibration.hpp"
#include "spray_frames.hpp"

using namespace mimic;

namespace {

constexpr int kFrames = 16;

struct Data {
  std::vector<Image> bayer, rgb;
  bench::SprayDetector detector = bench::spray_detector();
};

const Data& data() {
  static Data d = [] {
    Data d;
    for (PixelFormat f : {PixelFormat::bayer_rggb8, PixelFormat::rgb8})
      for (auto& set : bench::spray_frames(f, kFrames))
        for (auto& c : set.frames.cameras)
          (f == PixelFormat::rgb8 ? d.rgb : d.bayer).push_back(std::move(c.image));
    return d;
  }();
  return d;
}

// The OpenCV reference. Output in the same Blob type for the comparison.
struct OpenCvScratch {
  cv::Mat bgr, hsv, v, h, mask, labels, stats, centroids;
};

std::vector<Blob> opencv_blobs(const Image& img, const led_blobs::DetectorParams& p,
                               OpenCvScratch& s) {
  const cv::Mat raw(img.height, img.width, img.format == PixelFormat::rgb8 ? CV_8UC3 : CV_8UC1,
                    const_cast<uint8_t*>(img.pixels.data()), img.stride_bytes);
  if (img.format == PixelFormat::bayer_rggb8)
    cv::cvtColor(raw, s.bgr, cv::COLOR_BayerBG2BGR);  // OpenCV names RGGB "BayerBG"
  else
    cv::cvtColor(raw, s.bgr, cv::COLOR_RGB2BGR);
  cv::cvtColor(s.bgr, s.hsv, cv::COLOR_BGR2HSV_FULL);
  cv::extractChannel(s.hsv, s.v, 2);
  cv::extractChannel(s.hsv, s.h, 0);
  cv::threshold(s.v, s.mask, p.threshold_r - 1, 255, cv::THRESH_BINARY);
  const int n = cv::connectedComponentsWithStats(s.mask, s.labels, s.stats, s.centroids, 8, CV_32S);
  std::vector<Blob> out;
  for (int i = 1; i < n; ++i) {
    const int area = s.stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < p.min_area_px || area > p.max_area_px) continue;
    const cv::Rect box(s.stats.at<int>(i, cv::CC_STAT_LEFT), s.stats.at<int>(i, cv::CC_STAT_TOP),
                       s.stats.at<int>(i, cv::CC_STAT_WIDTH),
                       s.stats.at<int>(i, cv::CC_STAT_HEIGHT));
    const cv::Mat own = s.labels(box) == i;
    cv::Mat vv;
    s.v(box).copyTo(vv, own);
    const cv::Moments m = cv::moments(vv, false);
    if (m.m00 <= 0) continue;
    Blob b;
    b.u_px = box.x + m.m10 / m.m00;
    b.v_px = box.y + m.m01 / m.m00;
    b.area_px = area;
    b.hue_deg = cv::mean(s.h(box), own)[0] * 360.0 / 256.0;
    out.push_back(b);
  }
  return out;
}

using bench::median;
using bench::timed;

void BM_led_blobs(benchmark::State& state, bool bayer) {
  const Data& d = data();
  const auto& frames = bayer ? d.bayer : d.rgb;
  led_blobs::Workspace ws;
  size_t i = 0;
  timed(state, bayer ? "led_blobs bayer" : "led_blobs rgb", [&] {
    auto cb =
        led_blobs::detect(frames[i++ % frames.size()], d.detector.params, d.detector.classes, ws);
    benchmark::DoNotOptimize(cb);
  });
}

void BM_opencv(benchmark::State& state, bool bayer) {
  const Data& d = data();
  const auto& frames = bayer ? d.bayer : d.rgb;
  OpenCvScratch s;
  size_t i = 0;
  timed(state, bayer ? "opencv bayer" : "opencv rgb", [&] {
    auto b = opencv_blobs(frames[i++ % frames.size()], d.detector.params, s);
    benchmark::DoNotOptimize(b);
  });
}

BENCHMARK_CAPTURE(BM_led_blobs, bayer, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_opencv, bayer, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_led_blobs, rgb, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_opencv, rgb, false)->Unit(benchmark::kMicrosecond);

// Same blobs? Count per frame, and every OpenCV blob has one of ours within 0.5 px.
void compare(const char* what, const std::vector<Image>& frames) {
  const Data& d = data();
  OpenCvScratch s;
  int same_count = 0, matched = 0, total = 0;
  double worst = 0;
  for (const auto& f : frames) {
    auto ours = led_blobs::detect(f, d.detector.params, d.detector.classes);
    auto ref = opencv_blobs(f, d.detector.params, s);
    same_count += ours.blobs.size() == ref.size();
    for (const auto& r : ref) {
      ++total;
      double best = 1e9;
      for (const auto& o : ours.blobs)
        best = std::min(best, std::hypot(o.u_px - r.u_px, o.v_px - r.v_px));
      if (best < 0.5) ++matched;
      worst = std::max(worst, std::min(best, 99.0));
    }
  }
  std::printf(
      "%-6s %zu frames: same blob count in %d, %d of %d OpenCV blobs within 0.5 px of ours "
      "(largest distance %.3f px)\n",
      what, frames.size(), same_count, matched, total, worst);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  cv::setNumThreads(1);  // the goal is per core; OpenCV would otherwise spread over a thread pool
  data();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf(
      "\nmedian time per 1024x768 frame (%d rendered frames of the spray demonstration, one "
      "core)\n",
      2 * kFrames);
  for (const char* f : {"bayer", "rgb"}) {
    const double ours = median(bench::timings_ms()[std::string("led_blobs ") + f]);
    const double ref = median(bench::timings_ms()[std::string("opencv ") + f]);
    std::printf("%-6s led_blobs %.4f ms   opencv %.4f ms   ratio %.1fx\n", f, ours, ref,
                ours > 0 ? ref / ours : 0.0);
  }
  compare("bayer", data().bayer);
  compare("rgb", data().rgb);
  return 0;
}
