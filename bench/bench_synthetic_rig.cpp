// Synthetic rig rendering speed (a 1500-frame stereo run well under a minute).
// The renderer computes only windows around the spots and copies the background from a
// pre-drawn noise table; the baseline, in the same run, renders the same frame the direct way:
// Gaussian read noise drawn for every pixel of a float image (cv::randn), the same spots added,
// then converted to 8 bit. Reported: time per stereo frame and the ratio.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <mimic/synthetic_rig/render.hpp>
#include <mimic/synthetic_rig/scenario.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "bench_support.hpp"

namespace {

struct Fixture {
  mimic::RigCalibration rig = mimic::bench::demonstrator_rig();
  mimic::MarkerModel marker = mimic::bench::demonstrator_marker();
  mimic::sim::Scenario spray = mimic::sim::spray_scenario({});
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// Frame set i of the spray scenario (cycling), rendered by r with its exposure's poses.
mimic::FrameSet render_spray(const Fixture& f, mimic::sim::Renderer& r,
                             const mimic::sim::RenderConfig& cfg, size_t i) {
  const double t = f.spray.frame_t_s[i % f.spray.frame_t_s.size()];
  const auto samples = mimic::sim::exposure_poses(f.spray, t, cfg.exposure_s, cfg.blur_samples);
  mimic::FrameSet frames;
  mimic::LedTruth truth;
  r.render(static_cast<int64_t>(i), t, f.spray.pose_at(t + 0.0015), samples, -1, frames, truth);
  return frames;
}

void render_frames(benchmark::State& state, mimic::PixelFormat format) {
  auto& f = fixture();
  mimic::sim::RenderConfig cfg;
  cfg.format = format;
  mimic::sim::Renderer r(f.rig, f.marker, cfg);
  size_t i = 0;
  for (auto _ : state) {
    const mimic::FrameSet frames = render_spray(f, r, cfg, i);
    benchmark::DoNotOptimize(frames.cameras[0].image.pixels.data());
    ++i;
  }
  state.counters["stereo_frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Baseline: the same stereo frame with per-pixel noise over the whole image.
void full_frame_baseline(benchmark::State& state, int channels) {
  auto& f = fixture();
  mimic::sim::RenderConfig cfg;
  cfg.noise = false;
  cfg.format = channels == 3 ? mimic::PixelFormat::rgb8 : mimic::PixelFormat::bayer_rggb8;
  mimic::sim::Renderer spots(f.rig, f.marker, cfg);  // spots only; the noise is added per pixel
  const int w = f.rig.image_width, h = f.rig.image_height;
  cv::Mat noise(h, w, CV_32FC(channels)), out;
  size_t i = 0;
  for (auto _ : state) {
    mimic::FrameSet frames = render_spray(f, spots, cfg, i);
    for (auto& cam : frames.cameras) {
      cv::Mat img(h, w, CV_8UC(channels), cam.image.pixels.data());
      cv::randn(noise, cv::Scalar::all(0.0), cv::Scalar::all(cfg.read_noise_dn));
      img.convertTo(out, CV_32F);
      out += noise;
      out.convertTo(img, CV_8U);
    }
    benchmark::DoNotOptimize(frames.cameras[0].image.pixels.data());
    ++i;
  }
  state.counters["stereo_frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(render_frames, bayer, mimic::PixelFormat::bayer_rggb8)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(full_frame_baseline, bayer, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render_frames, rgb, mimic::PixelFormat::rgb8)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(full_frame_baseline, rgb, 3)->Unit(benchmark::kMillisecond);
// The renderer against the direct way, per pixel format (same run, wall time).
void print_ratios(const mimic::bench::RunTimes& rt) {
  std::printf("\n== Renderer against per-pixel noise over the whole frame (same run) ==\n");
  for (const char* format : {"bayer", "rgb"}) {
    const auto ours = rt.single.find(std::string("render_frames/") + format);
    const auto base = rt.single.find(std::string("full_frame_baseline/") + format);
    if (ours == rt.single.end() || base == rt.single.end()) continue;
    std::printf("  %-5s %8.3f ms per stereo frame, baseline %8.3f ms: x %.3f of the baseline\n",
                format, ours->second, base->second, ours->second / base->second);
  }
}

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  mimic::bench::RatioReporter reporter(mimic::bench::RatioReporter::Clock::wall, print_ratios);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
