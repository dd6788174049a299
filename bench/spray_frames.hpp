// Rendered frame sets for the benchmarks that need pictures: the synthetic rig's spray
// demonstration (thesis §5.2.4) filmed by the demonstrator rig, spread over the demonstration so
// that the marker is seen from many sides.
#pragma once

#include <mimic/led_blobs/led_blobs.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/synthetic_rig/render.hpp>
#include <mimic/synthetic_rig/scenario.hpp>
#include <vector>

#include "bench_support.hpp"

namespace mimic::bench {

struct SprayFrame {
  FrameSet frames;  // one image per camera of the demonstrator rig
  sim::Pose pose;   // the true pose at mid-exposure
};

// `count` frame sets in `format`, 89 frames apart (modulo the demonstration's length).
inline std::vector<SprayFrame> spray_frames(PixelFormat format, int count) {
  sim::RenderConfig cfg;
  cfg.format = format;
  sim::Renderer r(demonstrator_rig(), demonstrator_marker(), cfg);
  const sim::Scenario sc = sim::make_scenario("spray", sim::ScenarioOptions{});
  std::vector<SprayFrame> out;
  for (int k = 0; k < count; ++k) {
    const size_t i = (static_cast<size_t>(k) * 89) % sc.frame_t_s.size();
    const double t = sc.frame_t_s[i];
    SprayFrame f;
    f.pose = sc.pose_at(t + 0.0015);  // mid-exposure of the 3 ms flash
    LedTruth truth;
    r.render(sc.frame_index[i], t, f.pose, {}, -1, f.frames, truth);
    out.push_back(std::move(f));
  }
  return out;
}

// The detector as a pipeline runs it on these frames: default settings, the marker's colour
// classes for camera 0 of the demonstrator rig.
struct SprayDetector {
  std::vector<led_blobs::HueInterval> classes;
  led_blobs::DetectorParams params;
};
inline SprayDetector spray_detector() {
  const RigCalibration rig = demonstrator_rig();
  return {led_blobs::classes_for_camera(demonstrator_marker(), &rig, 0), {}};
}

}  // namespace mimic::bench
