// The pictures the fake GigE cameras serve: the synthetic rig's renderer (thesis §5.2, the same
// image formation as the synthetic_rig source) driven by the trigger of the cameras, so that the
// frames of one trigger show the same instant in every camera, as the synchronisation device
// makes the real cameras do (thesis §3.3.4).
//
// A trigger has an index: for free-running simulated cameras it is the realtime clock divided by
// the frame period (Aravis's simulator starts every frame at a whole multiple of its period on
// the realtime clock, so the cameras of one process share the index); with software triggers it
// is the count of triggers the camera received. The first trigger served shows the scenario's
// start, and the scenario repeats after its end. While a trigger is served, a worker thread
// renders the next one, so that a camera only copies its picture when it is triggered (a real
// camera's readout, not the renderer's time, lies between the trigger and the frame leaving it).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mimic/marker_model.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/rig_calibration.hpp>
#include <mimic/synthetic_rig/render.hpp>
#include <mimic/synthetic_rig/scenario.hpp>
#include <mutex>
#include <optional>
#include <thread>

namespace mimic::fake_cameras {

// Trigger index of a frame started at realtime `t_us` by a free-running camera of period
// `period_us` (> 0): floor(t_us / period_us).
int64_t trigger_index(int64_t t_us, int64_t period_us);

// Scenario time of trigger `trigger` when `first` was the first one served, `period_s` apart,
// wrapped into [0, duration_s) (duration_s <= 0: no wrap).
double scene_time_s(int64_t trigger, int64_t first, double period_s, double duration_s);

// One trigger's pictures and the truth behind them.
struct SceneFrame {
  int64_t trigger = 0;
  int64_t frame = 0;       // triggers since the first one served
  double t_scene_s = 0.0;  // scenario time shown
  FrameSet frames;         // one image per camera of the rig
  sim::Pose truth;         // marker pose at mid-exposure
};

class SceneFrames {
 public:
  SceneFrames(const RigCalibration& rig, const MarkerModel& marker, const sim::RenderConfig& cfg,
              sim::Scenario scenario);
  ~SceneFrames();
  SceneFrames(const SceneFrames&) = delete;
  SceneFrames& operator=(const SceneFrames&) = delete;

  // The frame of `trigger`, triggers `period_s` apart (rendered once, whichever camera asks
  // first; the last few are kept). `first_serve` is set for the first call of a trigger.
  // Thread-safe.
  std::shared_ptr<const SceneFrame> at(int64_t trigger, double period_s,
                                       bool* first_serve = nullptr);
  double duration_s() const { return duration_s_; }
  int cameras() const { return cameras_; }

 private:
  struct Entry {
    std::shared_ptr<const SceneFrame> frame;
    bool served = false;
  };
  struct Request {
    int64_t trigger = 0;
    double period_s = 0.0;
  };
  Entry* find(int64_t trigger);
  // Renders with the lock released; the caller has set rendering_ to the trigger.
  void render_into_cache(std::unique_lock<std::mutex>& lock, const Request& r);
  std::shared_ptr<SceneFrame> render(const Request& r, int64_t first);
  void work();

  std::mutex mu_;
  std::condition_variable cv_;
  sim::Renderer renderer_;  // used by whoever set rendering_, one at a time
  sim::Scenario scenario_;
  double exposure_s_ = 0.003;
  int blur_ = 1;
  int cameras_ = 0;
  double duration_s_ = 0.0;
  std::optional<int64_t> first_;
  std::optional<int64_t> rendering_;
  std::optional<Request> ahead_;  // for the worker
  bool stop_ = false;
  std::deque<Entry> cache_;
  std::thread worker_;
};

// Copies `src` into a camera buffer of `width` x `height` pixels in `format` (rows packed): the
// top-left part of the picture, black where the camera's region is larger. False (and the
// buffer left black) when the camera asks for another pixel format than the picture's, or the
// buffer is smaller than width x height x bytes per pixel.
bool fill_buffer(const Image& src, int width, int height, PixelFormat format, uint8_t* dst,
                 size_t dst_bytes);

}  // namespace mimic::fake_cameras
