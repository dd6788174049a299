// The Bayer-read-as-mono check (mimic/mosaic_check.hpp) against what a source does with every
// frame anyway: copying its pixels, and led_blobs detecting on it. Frames: the synthetic rig's
// Bayer RGGB renders of the spray demonstration (thesis demonstrator rig), read as mono8 bytes.
// After the benchmarks the program prints the median time per frame of each and the ratios; the
// check runs on at most kMosaicFramesChecked frames per camera, so its share of a run is smaller
// still.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <mimic/mosaic_check.hpp>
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
  std::vector<Image> bayer;
  bench::SprayDetector detector = bench::spray_detector();
};

const Data& data() {
  static Data d = [] {
    Data d;
    for (auto& f : bench::spray_frames(PixelFormat::bayer_rggb8, kFrames))
      d.bayer.push_back(std::move(f.frames.cameras[0].image));
    return d;
  }();
  return d;
}

using bench::median;
using bench::timed;

void BM_copy(benchmark::State& state) {
  const auto& frames = data().bayer;
  size_t i = 0;
  std::vector<uint8_t> out;
  timed(state, "copy", [&] {
    const Image& f = frames[i++ % frames.size()];
    out.assign(f.pixels.begin(), f.pixels.end());
    benchmark::DoNotOptimize(out.data());
  });
}

void BM_mosaic_evidence(benchmark::State& state) {
  const auto& frames = data().bayer;
  size_t i = 0;
  timed(state, "mosaic", [&] {
    const Image& f = frames[i++ % frames.size()];
    auto e = mosaic_evidence(f.pixels.data(), f.width, f.height, f.stride_bytes);
    benchmark::DoNotOptimize(e);
  });
}

void BM_led_blobs(benchmark::State& state) {
  const Data& d = data();
  led_blobs::Workspace ws;
  size_t i = 0;
  timed(state, "led_blobs", [&] {
    auto cb =
        led_blobs::detect(d.bayer[i++ % d.bayer.size()], d.detector.params, d.detector.classes, ws);
    benchmark::DoNotOptimize(cb);
  });
}

BENCHMARK(BM_copy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_mosaic_evidence)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_led_blobs)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const Data& d = data();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const double copy = median(bench::timings_ms()["copy"]);
  const double mosaic = median(bench::timings_ms()["mosaic"]);
  const double blobs = median(bench::timings_ms()["led_blobs"]);
  std::printf("\nmedian time per %dx%d Bayer frame (%d rendered frames, one core)\n",
              d.bayer[0].width, d.bayer[0].height, kFrames);
  std::printf("copy %.4f ms   mosaic check %.4f ms   led_blobs %.4f ms\n", copy, mosaic, blobs);
  std::printf("mosaic check / copy %.2f   mosaic check / led_blobs %.2f\n",
              copy > 0 ? mosaic / copy : 0.0, blobs > 0 ? mosaic / blobs : 0.0);
  int flagged = 0;
  for (const auto& f : d.bayer)
    flagged +=
        mosaic_evidence(f.pixels.data(), f.width, f.height, f.stride_bytes).looks_like_mosaic;
  std::printf("frames that look like a mosaic: %d of %d\n", flagged, kFrames);
  return 0;
}
