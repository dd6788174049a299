#include "mimic/trajectory_accumulator/assemble.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mimic::trajectory {

namespace {
std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}
bool finite_pose(const MarkerPose& p) {
  return p.position_mm.allFinite() && p.orientation.coeffs().allFinite() &&
         p.orientation.norm() > 0.5 && std::isfinite(p.t_s);
}
}  // namespace

double median_period_s(const std::vector<TrajectorySample>& s) {
  if (s.size() < 2) return 0.0;
  std::vector<double> dt;
  dt.reserve(s.size() - 1);
  for (size_t i = 1; i < s.size(); ++i) dt.push_back(s[i].t_s - s[i - 1].t_s);
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return dt[dt.size() / 2];
}

namespace {

// The tracked samples of the pose stream in time order: lost poses counted in tr.lost_poses,
// non-finite ones treated as lost and duplicates of a time dropped (warned); throws on a time that
// goes backwards or all poses lost.
std::vector<TrajectorySample> tracked_samples(const std::vector<MarkerPose>& poses, Trajectory& tr,
                                              std::vector<std::string>& warnings) {
  std::vector<TrajectorySample> samples;
  samples.reserve(poses.size());
  size_t nonfinite = 0, duplicates = 0;
  std::string first_lost;
  const MarkerPose* prev = nullptr;
  for (const auto& p : poses) {
    if (!std::isfinite(p.t_s))
      throw std::runtime_error("pose of frame " + std::to_string(p.frame) + " has no finite time");
    if (prev && p.t_s < prev->t_s)
      throw std::runtime_error("timestamps go backwards: frame " + std::to_string(p.frame) +
                               fmt(" at t = %.6f s comes after frame ", p.t_s) +
                               std::to_string(prev->frame) +
                               fmt(" at t = %.6f s; poses must be in time order", prev->t_s));
    if (prev && p.t_s == prev->t_s) {
      ++duplicates;
      continue;
    }
    prev = &p;
    if (p.status != PoseStatus::ok) {
      ++tr.lost_poses;
      if (first_lost.empty())
        first_lost = "frame " + std::to_string(p.frame) + ": " +
                     (p.lost_reason.empty() ? std::string("lost") : p.lost_reason);
      continue;
    }
    if (!finite_pose(p)) {
      ++nonfinite;
      ++tr.lost_poses;
      if (nonfinite == 1)
        warnings.push_back("frame " + std::to_string(p.frame) +
                           fmt(" (t = %.3f s): NaN or infinite pose treated as lost", p.t_s));
      continue;
    }
    TrajectorySample s;
    s.frame = p.frame;
    s.t_s = p.t_s;
    s.position_mm = p.position_mm;
    s.orientation = p.orientation.normalized();
    s.source = SampleSource::tracked;
    s.leds_used = p.leds_used;
    s.rms_px = p.rms_px;
    samples.push_back(s);
  }
  if (nonfinite > 1)
    warnings.push_back(std::to_string(nonfinite) +
                       " poses with NaN or infinite values treated as lost");
  if (duplicates > 0)
    warnings.push_back(
        std::to_string(duplicates) +
        " poses with a duplicate timestamp dropped (the first one of each time kept)");
  if (samples.empty())
    throw std::runtime_error("all " + std::to_string(poses.size()) + " poses were lost (first: " +
                             first_lost + "): there is no trajectory to program");
  return samples;
}

// The I/O events sorted by time (stable), each outside [t0, t1] moved to that end and warned;
// throws on a non-finite time or value.
std::vector<IoEvent> events_in_span(std::vector<IoEvent> io, double t0, double t1, Trajectory& tr,
                                    std::vector<std::string>& warnings) {
  for (const auto& e : io)
    if (!std::isfinite(e.t_s) || !std::isfinite(e.value))
      throw std::runtime_error("I/O event '" + e.signal + "' has a non-finite time or value");
  std::stable_sort(io.begin(), io.end(),
                   [](const IoEvent& a, const IoEvent& b) { return a.t_s < b.t_s; });
  for (auto& e : io) {
    if (e.t_s < t0 || e.t_s > t1) {
      warnings.push_back("I/O event '" + e.signal +
                         fmt("' = %g at t = %.3f s is outside the trajectory [%.3f, %.3f] s",
                             e.value, e.t_s, t0, t1) +
                         (e.t_s < t0 ? ": moved to its start" : ": moved to its end"));
      tr.notes.push_back(warnings.back());
      e.t_s = std::clamp(e.t_s, t0, t1);
    }
  }
  return io;
}

}  // namespace

Trajectory assemble_trajectory(const std::vector<MarkerPose>& poses, std::vector<IoEvent> io,
                               std::vector<std::string>& warnings) {
  if (poses.empty())
    throw std::runtime_error("the pose stream is empty: there is no trajectory to program");
  Trajectory tr;
  std::vector<TrajectorySample> samples = tracked_samples(poses, tr, warnings);
  if (tr.lost_poses > 0)
    tr.notes.push_back(std::to_string(tr.lost_poses) + " of " + std::to_string(poses.size()) +
                       " poses lost");
  tr.period_s = median_period_s(samples);
  tr.io = events_in_span(std::move(io), samples.front().t_s, samples.back().t_s, tr, warnings);
  tr.pieces.push_back(std::move(samples));
  return tr;
}

}  // namespace mimic::trajectory
