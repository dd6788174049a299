#include "mimic/fake_cameras/scene_frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mimic::fake_cameras {

namespace {
constexpr size_t kCachedFrames = 8;
}

int64_t trigger_index(int64_t t_us, int64_t period_us) {
  // floor division, also for times before the epoch
  const int64_t q = t_us / period_us;
  return (t_us % period_us != 0 && t_us < 0) ? q - 1 : q;
}

double scene_time_s(int64_t trigger, int64_t first, double period_s, double duration_s) {
  const double t = static_cast<double>(trigger - first) * period_s;
  if (duration_s <= 0.0) return t;
  const double wrapped = std::fmod(t, duration_s);
  return wrapped < 0.0 ? wrapped + duration_s : wrapped;
}

SceneFrames::SceneFrames(const RigCalibration& rig, const MarkerModel& marker,
                         const sim::RenderConfig& cfg, sim::Scenario scenario)
    : renderer_(rig, marker, cfg),
      scenario_(std::move(scenario)),
      exposure_s_(cfg.exposure_s),
      blur_(cfg.blur_samples),
      cameras_(static_cast<int>(rig.cameras.size())) {
  // The scenario ends one frame period after its last trigger instant.
  if (scenario_.frame_t_s.size() >= 2) {
    const auto n = scenario_.frame_t_s.size();
    const double period = (scenario_.frame_t_s[n - 1] - scenario_.frame_t_s[0]) / (n - 1.0);
    duration_s_ = scenario_.frame_t_s[n - 1] + period;
  }
  worker_ = std::thread([this] { work(); });
}

SceneFrames::~SceneFrames() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

SceneFrames::Entry* SceneFrames::find(int64_t trigger) {
  for (auto& e : cache_)
    if (e.frame->trigger == trigger) return &e;
  return nullptr;
}

std::shared_ptr<SceneFrame> SceneFrames::render(const Request& r, int64_t first) {
  auto f = std::make_shared<SceneFrame>();
  f->trigger = r.trigger;
  f->frame = r.trigger - first;
  f->t_scene_s = scene_time_s(r.trigger, first, r.period_s, duration_s_);
  // As the synthetic_rig source: the truth is the pose at mid-exposure, where the centroid of a
  // motion-blurred spot lies; the picture integrates `blur_` instants over the exposure.
  const double t = f->t_scene_s;
  f->truth = scenario_.pose_at(t + 0.5 * exposure_s_);
  std::vector<sim::Pose> samples;
  if (blur_ > 1)
    for (int k = 0; k < blur_; ++k)
      samples.push_back(scenario_.pose_at(t + (k + 0.5) / blur_ * exposure_s_));
  LedTruth led_truth;
  renderer_.render(f->frame, t, f->truth, samples, scenario_.lit_colour(t + 0.5 * exposure_s_),
                   f->frames, led_truth);
  return f;
}

void SceneFrames::render_into_cache(std::unique_lock<std::mutex>& lock, const Request& r) {
  const int64_t first = *first_;
  lock.unlock();
  auto f = render(r, first);
  lock.lock();
  cache_.push_back(Entry{std::move(f), false});
  if (cache_.size() > kCachedFrames) cache_.pop_front();
  rendering_.reset();
  cv_.notify_all();
}

std::shared_ptr<const SceneFrame> SceneFrames::at(int64_t trigger, double period_s,
                                                  bool* first_serve) {
  std::unique_lock lock(mu_);
  if (!first_) first_ = trigger;
  Entry* e = nullptr;
  while (!(e = find(trigger))) {
    if (rendering_) {
      cv_.wait(lock);
      continue;
    }
    rendering_ = trigger;
    render_into_cache(lock, Request{trigger, period_s});
  }
  if (first_serve) *first_serve = !e->served;
  e->served = true;
  auto frame = e->frame;
  if (!find(trigger + 1)) {
    ahead_ = Request{trigger + 1, period_s};
    cv_.notify_all();
  }
  return frame;
}

void SceneFrames::work() {
  std::unique_lock lock(mu_);
  for (;;) {
    cv_.wait(lock, [&] { return stop_ || (ahead_ && !rendering_); });
    if (stop_) return;
    const Request r = *ahead_;
    ahead_.reset();
    if (find(r.trigger)) continue;
    rendering_ = r.trigger;
    render_into_cache(lock, r);
  }
}

bool fill_buffer(const Image& src, int width, int height, PixelFormat format, uint8_t* dst,
                 size_t dst_bytes) {
  const int bpp = channels(format);
  const size_t row_bytes = static_cast<size_t>(width) * static_cast<size_t>(bpp);
  if (bpp == 0 || width <= 0 || height <= 0 || dst_bytes < row_bytes * height) return false;
  std::memset(dst, 0, row_bytes * height);
  if (src.format != format) return false;
  const int w = std::min(width, src.width), h = std::min(height, src.height);
  for (int y = 0; y < h; ++y)
    std::memcpy(dst + row_bytes * y, src.row(y), static_cast<size_t>(w) * bpp);
  return true;
}

}  // namespace mimic::fake_cameras
