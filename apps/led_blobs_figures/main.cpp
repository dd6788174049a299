// led_blobs_figures: the detection figures (thesis §5.2.2.2, Table 5.3), measured on
// the synthetic rig against its LED truth. Independent of the tests (no assertions): it prints.
//
//   led_blobs_figures [--frames N] [--format bayer_rggb8|rgb8] [--lamps N] [--hot N] [--seed S]
//                     [--rig FILE] [--marker FILE] [--threshold DN] [--window SIGMA_PX]
//                     [--calibrate] [--verbose]
//
// --calibrate first runs the colour_calibration scenario through the detector and fits
// per-camera classes (colour_calibration_algo), as thesis §5.2.2.1 does before Table 5.3; without
// it the marker's default classes are used.
//
// For every camera image: the LEDs that are visible and not overlapping another (LedTruthPoint
// visible && !overlapping) are matched to the nearest blob within 3 px. Reported: centroid error
// RMS and max over matched LEDs, recall, false blobs (a blob farther than 3 px from every LED that
// reached the image, drawn or not) per stereo frame, and the colour confusion of matched LEDs in
// the form of thesis Table 5.3 (F/P: another colour classified as this one; F/N: this colour
// classified as another, unknown included).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mimic/synthetic_rig/render.hpp>
#include <mimic/synthetic_rig/scenario.hpp>
#include <string>
#include <vector>

#include "mimic/colour_calibration/colour_calibration.hpp"
#include "mimic/led_blobs/led_blobs.hpp"
#include "mimic/marker_model.hpp"
#include "mimic/rig_calibration.hpp"

#ifndef MIMIC_SOURCE_DIR
#define MIMIC_SOURCE_DIR "."
#endif

using namespace mimic;

namespace {

struct Args {
  int frames = 1500, lamps = 0, hot = 0;
  bool verbose = false, calibrate = false;
  int threshold = -1;
  double window = -1;
  uint64_t seed = 1;
  std::string format = "bayer_rggb8";
  std::string rig_file = MIMIC_SOURCE_DIR "/pipelines/rigs/demonstrator.yaml";
  std::string marker_file = MIMIC_SOURCE_DIR "/pipelines/markers/dodecahedron20.yaml";
  std::string scenario = "spray";
};

// The options of the comment above; exits with status 2 on a bad one.
Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", argv[i]);
        std::exit(2);
      }
      return argv[++i];
    };
    const std::string o = argv[i];
    if (o == "--frames")
      a.frames = std::stoi(next());
    else if (o == "--format")
      a.format = next();
    else if (o == "--lamps")
      a.lamps = std::stoi(next());
    else if (o == "--hot")
      a.hot = std::stoi(next());
    else if (o == "--seed")
      a.seed = std::stoull(next());
    else if (o == "--rig")
      a.rig_file = next();
    else if (o == "--marker")
      a.marker_file = next();
    else if (o == "--scenario")
      a.scenario = next();
    else if (o == "--verbose")
      a.verbose = true;
    else if (o == "--calibrate")
      a.calibrate = true;
    else if (o == "--threshold")
      a.threshold = std::stoi(next());
    else if (o == "--window")
      a.window = std::stod(next());
    else {
      std::fprintf(stderr, "unknown option %s (see the comment at the top of main.cpp)\n",
                   o.c_str());
      std::exit(2);
    }
  }
  return a;
}

using Classes = std::vector<std::vector<led_blobs::HueInterval>>;

// Per-camera classes fitted from the colour_calibration scenario (thesis §5.2.2.1), printed.
Classes calibrated_classes(const RigCalibration& rig, const MarkerModel& marker,
                           sim::Renderer& renderer, const sim::RenderConfig& cfg,
                           const sim::ScenarioOptions& o, const led_blobs::DetectorParams& p,
                           led_blobs::Workspace& ws) {
  const sim::Scenario cs = sim::make_scenario("colour_calibration", o);
  std::vector<colour_calibration::HueSample> samples;
  for (size_t i = 0; i < cs.frame_t_s.size(); ++i) {
    const double t = cs.frame_t_s[i];
    const int lit = cs.lit_colour(t + 0.5 * cfg.exposure_s);
    if (lit < 0) continue;
    FrameSet fs;
    LedTruth truth;
    renderer.render(cs.frame_index[i], t, cs.pose_at(t + 0.5 * cfg.exposure_s), {}, lit, fs, truth);
    for (size_t c = 0; c < fs.cameras.size(); ++c)
      for (const auto& b : led_blobs::detect(fs.cameras[c].image, p, {}, ws).blobs)
        samples.push_back({static_cast<int>(c), lit, b.hue_deg});
  }
  const auto fit = colour_calibration::fit(samples, static_cast<int>(rig.cameras.size()), marker);
  for (const auto& w : fit.warnings) std::printf("colour calibration: %s\n", w.c_str());
  RigCalibration calibrated = rig;
  calibrated.hue_classes = fit.classes;
  Classes classes;
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    classes.push_back(led_blobs::classes_for_camera(marker, &calibrated, static_cast<int>(c)));
    for (const auto& h : fit.classes[c])
      std::printf("camera %zu %-7s [%6.1f, %6.1f] deg\n", c, h.colour.c_str(), h.hue_min_deg,
                  h.hue_max_deg);
  }
  return classes;
}

struct Figures {
  explicit Figures(int nc) : confusion(nc, std::vector<long>(nc + 1, 0)) {}
  std::vector<std::vector<long>> confusion;  // [true][found | unknown]
  long expected = 0, matched = 0, false_blobs = 0, not_ok = 0, images = 0;
  double sum_sq = 0, max_err = 0, detect_ms = 0;
  std::vector<double> errors;
  int shown = 0;
};

// One image's blobs against its LED truth: matches within 3 px, their errors and colours, and the
// blobs far from every LED that reached the image.
void score_image(const CameraBlobs& cb, const std::vector<LedTruthPoint>& leds, int f, size_t c,
                 bool verbose, Figures& fig) {
  const int nc = static_cast<int>(fig.confusion.size());
  if (!cb.ok) ++fig.not_ok;
  std::vector<bool> used(cb.blobs.size(), false);
  for (const auto& l : leds) {
    if (!l.visible || l.overlapping) continue;
    ++fig.expected;
    int best = -1;
    double bd = 3.0;
    for (size_t b = 0; b < cb.blobs.size(); ++b) {
      const double d = std::hypot(cb.blobs[b].u_px - l.pixel.x(), cb.blobs[b].v_px - l.pixel.y());
      if (d < bd) bd = d, best = static_cast<int>(b);
    }
    if (best < 0) {
      if (verbose && fig.shown++ < 40)
        std::printf(
            "missed: frame %d cam %zu led %d colour %d at (%.2f, %.2f) peak %.1f DN sigma %.2f "
            "angle %.1f deg nearest %.1f px; %s\n",
            f, c, l.led_id, l.colour, l.pixel.x(), l.pixel.y(), l.peak_dn, l.sigma_px,
            l.viewing_angle_deg, l.nearest_px, cb.ok ? "" : cb.status.c_str());
      continue;
    }
    if (verbose && bd > 0.5 && fig.shown++ < 40)
      std::printf(
          "large error %.2f px: frame %d cam %zu led %d colour %d peak %.1f sigma %.2f nearest "
          "%.1f area %d\n",
          bd, f, c, l.led_id, l.colour, l.peak_dn, l.sigma_px, l.nearest_px,
          cb.blobs[best].area_px);
    ++fig.matched;
    used[best] = true;
    fig.sum_sq += bd * bd;
    fig.max_err = std::max(fig.max_err, bd);
    fig.errors.push_back(bd);
    const int found = cb.blobs[best].colour;
    fig.confusion[l.colour][found < 0 ? nc : found]++;
  }
  for (size_t b = 0; b < cb.blobs.size(); ++b) {
    if (used[b]) continue;
    bool near_led = false;
    for (const auto& l : leds)
      if ((l.drawn || l.visible) &&
          std::hypot(cb.blobs[b].u_px - l.pixel.x(), cb.blobs[b].v_px - l.pixel.y()) < 3.0)
        near_led = true;
    if (near_led) continue;
    ++fig.false_blobs;
    if (verbose && fig.shown++ < 60)
      std::printf(
          "false blob: frame %d cam %zu at (%.1f, %.1f) area %d peak %d hue %.0f colour %d\n", f, c,
          cb.blobs[b].u_px, cb.blobs[b].v_px, cb.blobs[b].area_px, cb.blobs[b].peak,
          cb.blobs[b].hue_deg, cb.blobs[b].colour);
  }
}

void print_figures(const Args& a, int count, const MarkerModel& marker, Figures& fig) {
  std::sort(fig.errors.begin(), fig.errors.end());
  auto pct = [&](double q) {
    return fig.errors.empty() ? 0.0
                              : fig.errors[std::min(fig.errors.size() - 1,
                                                    static_cast<size_t>(q * fig.errors.size()))];
  };
  std::printf("synthetic rig '%s', %d stereo frames, %s, lamps %d, hot pixels %d, seed %llu\n",
              a.scenario.c_str(), count, a.format.c_str(), a.lamps, a.hot,
              static_cast<unsigned long long>(a.seed));
  std::printf("visible non-overlapping LEDs: %ld, matched %ld, recall %.4f %%\n", fig.expected,
              fig.matched, fig.expected ? 100.0 * fig.matched / fig.expected : 0.0);
  std::printf("centroid error: RMS %.4f px, median %.4f, 99th pct %.4f, max %.4f px\n",
              fig.matched ? std::sqrt(fig.sum_sq / fig.matched) : 0.0, pct(0.5), pct(0.99),
              fig.max_err);
  std::printf("false blobs: %ld in %ld images = %.4f per stereo frame\n", fig.false_blobs,
              fig.images, count ? static_cast<double>(fig.false_blobs) / count : 0.0);
  std::printf("images with ok = false: %ld\n", fig.not_ok);
  std::printf("detector time: %.3f ms per image (this loop, incl. cache misses)\n",
              fig.images ? fig.detect_ms / fig.images : 0.0);
  const int nc = static_cast<int>(fig.confusion.size());
  const auto& confusion = fig.confusion;
  std::printf("\nTable 5.3 form: cluster colour classification, %ld images\n", fig.images);
  std::printf("%-8s %18s %18s\n", "colour", "F/P", "F/N");
  for (int c = 0; c < nc; ++c) {
    long fp = 0, fn = 0, total = 0, classified_as = 0;
    for (int t = 0; t < nc; ++t) {
      if (t != c) fp += confusion[t][c];
      classified_as += confusion[t][c];
    }
    for (int k = 0; k <= nc; ++k) {
      total += confusion[c][k];
      if (k != c) fn += confusion[c][k];
    }
    std::printf("%-8s %8ld (%6.3f %%) %8ld (%6.3f %%)\n", marker.colours[c].name.c_str(), fp,
                classified_as ? 100.0 * fp / classified_as : 0.0, fn,
                total ? 100.0 * fn / total : 0.0);
  }
  std::printf("\nconfusion (rows true, columns found):\n%-8s", "");
  for (int c = 0; c < nc; ++c) std::printf(" %8s", marker.colours[c].name.c_str());
  std::printf(" %8s\n", "unknown");
  for (int t = 0; t < nc; ++t) {
    std::printf("%-8s", marker.colours[t].name.c_str());
    for (int k = 0; k <= nc; ++k) std::printf(" %8ld", confusion[t][k]);
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse_args(argc, argv);
  const RigCalibration rig = read_rig_calibration(a.rig_file);
  const MarkerModel marker = read_marker_model(a.marker_file);
  sim::RenderConfig cfg;
  cfg.format = a.format == "rgb8" ? PixelFormat::rgb8 : PixelFormat::bayer_rggb8;
  cfg.lamp_spots = a.lamps;
  cfg.hot_pixels = a.hot;
  cfg.seed = a.seed;
  sim::Renderer renderer(rig, marker, cfg);
  sim::ScenarioOptions o;
  o.seed = a.seed;
  o.colour_count = static_cast<int>(marker.colours.size());
  const sim::Scenario sc = sim::make_scenario(a.scenario, o);
  const int count = std::min<int>(a.frames, static_cast<int>(sc.frame_t_s.size()));

  led_blobs::DetectorParams p;
  if (a.threshold > 0) p.threshold_r = p.threshold_g = p.threshold_b = a.threshold;
  if (a.window >= 0) p.window_sigma_px = a.window;
  led_blobs::Workspace ws;
  Classes classes;
  if (a.calibrate) {
    classes = calibrated_classes(rig, marker, renderer, cfg, o, p, ws);
  } else {
    for (size_t c = 0; c < rig.cameras.size(); ++c)
      classes.push_back(led_blobs::classes_for_camera(marker, &rig, static_cast<int>(c)));
  }

  Figures fig(static_cast<int>(marker.colours.size()));
  for (int f = 0; f < count; ++f) {
    const double t = sc.frame_t_s[f];
    const sim::Pose mid = sc.pose_at(t + 0.5 * cfg.exposure_s);
    std::vector<sim::Pose> samples;
    for (int k = 0; k < cfg.blur_samples && cfg.blur_samples > 1; ++k)
      samples.push_back(sc.pose_at(t + (k + 0.5) / cfg.blur_samples * cfg.exposure_s));
    FrameSet fs;
    LedTruth truth;
    renderer.render(sc.frame_index[f], t, mid, samples, sc.lit_colour(t + 0.5 * cfg.exposure_s), fs,
                    truth);
    for (size_t c = 0; c < fs.cameras.size(); ++c) {
      ++fig.images;
      const auto t0 = std::chrono::steady_clock::now();
      const CameraBlobs cb = led_blobs::detect(fs.cameras[c].image, p, classes[c], ws);
      fig.detect_ms +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      score_image(cb, truth.cameras[c], f, c, a.verbose, fig);
    }
    if ((f + 1) % 250 == 0) std::fprintf(stderr, "  %d / %d frames\n", f + 1, count);
  }
  print_figures(a, count, marker, fig);
  return 0;
}
