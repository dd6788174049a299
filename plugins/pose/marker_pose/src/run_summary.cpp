#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mimic/marker_pose/pose_estimator.hpp"

namespace mimic::marker_pose {

namespace {
constexpr double kBinPx = 0.01;
constexpr int kBins = 2000;  // 0..20 px; larger residuals fall into the last bin
}  // namespace

RunSummary::RunSummary(int cameras) : histogram_(cameras, std::vector<int>(kBins, 0)) {}

void RunSummary::add(const MarkerPose& pose, const PoseDebug& debug,
                     const std::vector<std::vector<double>>& residuals_px) {
  ++frames_;
  if (pose.status == PoseStatus::ok) {
    ++ok_;
    tracked_ += debug.tracked;
  } else {
    const int r = static_cast<int>(debug.reason.value_or(LostReason::no_match));
    if (lost_[r]++ == 0) example_[r] = "frame " + std::to_string(pose.frame) + ": " + debug.detail;
  }
  for (size_t c = 0; c < residuals_px.size() && c < histogram_.size(); ++c)
    for (double r : residuals_px[c]) {
      const int bin = std::isfinite(r) ? static_cast<int>(r / kBinPx) : kBins - 1;
      ++histogram_[c][std::clamp(bin, 0, kBins - 1)];
    }
}

double RunSummary::residual_quantile_px(int camera, double p) const {
  const auto& h = histogram_.at(camera);
  long total = 0;
  for (int n : h) total += n;
  if (total == 0) return std::nan("");
  const double target = p * static_cast<double>(total);
  long run = 0;
  for (int b = 0; b < kBins; ++b) {
    run += h[b];
    if (static_cast<double>(run) >= target) return (b + 0.5) * kBinPx;
  }
  return kBins * kBinPx;
}

std::string RunSummary::text() const {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "%d frames, pose in %d (%.2f %%), %d of them tracked frame to frame", frames_, ok_,
                frames_ ? 100.0 * ok_ / frames_ : 0.0, tracked_);
  std::string s = buf;
  for (int r = 0; r < kLostReasonCount; ++r) {
    if (lost_[r] == 0) continue;
    std::snprintf(buf, sizeof buf, "; lost: %s %d", lost_reason_text(static_cast<LostReason>(r)),
                  lost_[r]);
    s += buf;
    s += " (first at " + example_[r] + ")";
  }
  for (size_t c = 0; c < histogram_.size(); ++c) {
    std::snprintf(buf, sizeof buf, "; camera %zu residual median %.2f px, 95th percentile %.2f px",
                  c, residual_quantile_px(static_cast<int>(c), 0.5),
                  residual_quantile_px(static_cast<int>(c), 0.95));
    s += buf;
  }
  return s;
}

}  // namespace mimic::marker_pose
