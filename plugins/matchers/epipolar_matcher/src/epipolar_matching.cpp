#include "mimic/epipolar_matcher/epipolar_matching.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mimic/geometry/epipolar.hpp"
#include "mimic/geometry/triangulation.hpp"

namespace mimic::epipolar {

namespace {

Eigen::Vector2d pinhole_px(const CameraModel& c, const Eigen::Vector3d& X, bool* in_front) {
  const Eigen::Vector3d xc = c.R * X + c.t;
  *in_front = xc.z() > 0.0;
  return (c.K * (xc / xc.z())).head<2>();
}

bool inside_image(const CameraModel& cam, const Blob& blob) {
  if (!std::isfinite(blob.u_px) || !std::isfinite(blob.v_px)) return false;
  return cam.width <= 0 || (blob.u_px >= -0.5 && blob.u_px <= cam.width - 0.5 &&
                            blob.v_px >= -0.5 && blob.v_px <= cam.height - 0.5);
}

}  // namespace

bool compatible(const Confusions& confusable, int a, int b, int* colour, int* alt_colour) {
  if (a < 0 || b < 0) return false;
  if (a == b) {
    *colour = a;
    *alt_colour = -1;
    for (const auto& [truth, read_as] : confusable) {
      if (read_as == a) *alt_colour = truth;  // both images may have read the LED wrongly
    }
    return true;
  }
  for (const auto& [truth, read_as] : confusable) {
    if ((a == truth && b == read_as) || (a == read_as && b == truth)) {
      *colour = truth;  // only the true colour can be read as the other, not the reverse
      *alt_colour = -1;
      return true;
    }
  }
  return false;
}

std::vector<Observation> usable_observations(const CameraBlobs& cb, const CameraModel& cam, int c,
                                             int max_blobs, std::vector<std::string>* notes) {
  std::vector<Observation> out;
  const std::string who = "camera " + std::to_string(c) + ": ";
  if (!cb.ok) {
    notes->push_back(who + (cb.status.empty() ? "no frame" : cb.status));
    return out;
  }
  if (static_cast<int>(cb.blobs.size()) > max_blobs) {
    notes->push_back(who + std::to_string(cb.blobs.size()) +
                     " blobs, more than max_blobs_per_camera " + std::to_string(max_blobs) +
                     ", ignored");
    return out;
  }
  int bad = 0;
  for (int b = 0; b < static_cast<int>(cb.blobs.size()); ++b) {
    const Blob& blob = cb.blobs[b];
    if (!inside_image(cam, blob)) {
      ++bad;
      continue;
    }
    if (blob.colour < 0) continue;
    Observation o;
    o.blob = b;
    o.colour = blob.colour;
    o.pixel_px = {blob.u_px, blob.v_px};
    o.normalised = undistort_normalised(cam, o.pixel_px);
    o.ideal_px = (cam.K * o.normalised.homogeneous()).head<2>();
    if (!o.normalised.allFinite()) {
      ++bad;
      continue;
    }
    out.push_back(o);
  }
  if (bad > 0)
    notes->push_back(who + std::to_string(bad) +
                     " blobs with a NaN or out-of-image centroid dropped");
  return out;
}

ViewsPoint triangulate_views(const std::vector<CameraModel>& cameras,
                             const std::vector<View>& views, double threshold_px) {
  Matrix34d P[16];
  Eigen::Vector2d x[16];
  const size_t n = std::min<size_t>(views.size(), 16);
  for (size_t i = 0; i < n; ++i) {
    const CameraModel& cam = cameras[views[i].camera];
    P[i].leftCols<3>() = cam.R;
    P[i].col(3) = cam.t;
    x[i] = views[i].obs->normalised;
  }
  ViewsPoint out;
  const Triangulation t =
      triangulate_linear(std::span<const Matrix34d>(P, n), std::span<const Eigen::Vector2d>(x, n));
  if (!t.ok) return out;
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    bool front = false;
    const Eigen::Vector2d p = pinhole_px(cameras[views[i].camera], t.point, &front);
    if (!front) return out;
    sum += (p - views[i].obs->ideal_px).squaredNorm();
  }
  out.position_mm = t.point;
  out.rms_px = std::sqrt(sum / static_cast<double>(n));
  out.ok = out.rms_px <= threshold_px;
  return out;
}

std::vector<View> extend_views(const std::vector<CameraModel>& cameras,
                               const std::vector<std::vector<Observation>>& obs,
                               const std::vector<View>& views, const Eigen::Vector3d& X, int colour,
                               int alt_colour, const MatcherConfig& config) {
  std::vector<View> ext = views;
  for (int k = 0; k < static_cast<int>(cameras.size()); ++k) {
    const bool used =
        std::any_of(views.begin(), views.end(), [k](const View& v) { return v.camera == k; });
    if (used) continue;
    bool front = false;
    const Eigen::Vector2d p = pinhole_px(cameras[k], X, &front);
    if (!front) continue;
    const Observation* best = nullptr;
    double best_d = 2.0 * config.threshold_px;
    for (const Observation& o : obs[k]) {
      int c2 = -1, a2 = -1;
      if (!compatible(config.confusable, colour, o.colour, &c2, &a2) &&
          !(alt_colour >= 0 && compatible(config.confusable, alt_colour, o.colour, &c2, &a2)))
        continue;
      const double d = (o.ideal_px - p).norm();
      if (d < best_d) {
        best_d = d;
        best = &o;
      }
    }
    if (best) ext.push_back({k, best});
  }
  std::sort(ext.begin(), ext.end(),
            [](const View& l, const View& r) { return l.camera < r.camera; });
  return ext;
}

std::vector<Candidate> keep_largest_view_sets(std::vector<KeyedCandidate> raw) {
  std::sort(raw.begin(), raw.end(),
            [](const KeyedCandidate& l, const KeyedCandidate& r) { return l.key < r.key; });
  raw.erase(
      std::unique(raw.begin(), raw.end(),
                  [](const KeyedCandidate& l, const KeyedCandidate& r) { return l.key == r.key; }),
      raw.end());
  std::vector<Candidate> out;
  for (size_t a = 0; a < raw.size(); ++a) {
    bool subset = false;
    for (size_t b = 0; b < raw.size() && !subset; ++b) {
      if (a == b || raw[b].key.size() <= raw[a].key.size()) continue;
      subset =
          std::includes(raw[b].key.begin(), raw[b].key.end(), raw[a].key.begin(), raw[a].key.end());
    }
    if (!subset) out.push_back(std::move(raw[a].candidate));
  }
  return out;
}

bool cap_candidates(std::vector<Candidate>* candidates, int max_candidates) {
  if (static_cast<int>(candidates->size()) <= max_candidates) return true;
  std::stable_sort(
      candidates->begin(), candidates->end(),
      [](const Candidate& l, const Candidate& r) { return l.residual_px < r.residual_px; });
  candidates->resize(max_candidates);
  return false;
}

Matcher::Matcher(std::vector<CameraModel> cameras, MatcherConfig config)
    : cameras_(std::move(cameras)), config_(std::move(config)) {
  const size_t n = cameras_.size();
  if (n < 2) {
    throw std::runtime_error("epipolar matching needs at least two cameras, the rig has " +
                             std::to_string(n));
  }
  F_.assign(n, std::vector<Eigen::Matrix3d>(n, Eigen::Matrix3d::Zero()));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      try {
        F_[i][j] = fundamental_from_projections(cameras_[i].projection(), cameras_[j].projection());
      } catch (const std::exception& e) {
        throw std::runtime_error("cameras " + std::to_string(i) + " and " + std::to_string(j) +
                                 " of the rig give no fundamental matrix (" + e.what() + ")");
      }
    }
  }
}

bool Matcher::candidate_of(const std::vector<std::vector<Observation>>& obs,
                           std::vector<View> views, int colour, int alt,
                           KeyedCandidate* out) const {
  ViewsPoint point = triangulate_views(cameras_, views, config_.threshold_px);
  if (!point.ok) return false;
  if (cameras_.size() > 2) {
    std::vector<View> ext =
        extend_views(cameras_, obs, views, point.position_mm, colour, alt, config_);
    if (ext.size() > views.size()) {
      const ViewsPoint better = triangulate_views(cameras_, ext, config_.threshold_px);
      if (better.ok) {
        views = std::move(ext);
        point = better;
      }
    }
  }
  Candidate& cand = out->candidate;
  cand.position_mm = point.position_mm;
  cand.residual_px = point.rms_px;
  cand.colour = colour;
  cand.alt_colour = alt;
  for (const View& v : views) {
    // A colour read differently in a third view narrows the LED's colour.
    if (v.obs->colour != colour && v.obs->colour != alt) {
      int c3 = -1, a3 = -1;
      if (compatible(colour, v.obs->colour, &c3, &a3)) {
        cand.colour = c3;
        cand.alt_colour = -1;
      }
    }
    cand.views.push_back({v.camera, v.obs->blob, v.obs->pixel_px.x(), v.obs->pixel_px.y()});
    out->key.emplace_back(v.camera, v.obs->blob);
  }
  return true;
}

CandidateSet Matcher::match(const BlobSet& blobs) const {
  CandidateSet out;
  out.frame = blobs.frame;
  out.t_s = blobs.t_s;
  const int n_cam = static_cast<int>(cameras_.size());
  if (static_cast<int>(blobs.cameras.size()) != n_cam) {
    throw std::runtime_error("the blobs packet has " + std::to_string(blobs.cameras.size()) +
                             " cameras but the rig calibration has " + std::to_string(n_cam));
  }
  std::vector<std::string> notes;
  std::vector<std::vector<Observation>> obs(n_cam);
  for (int c = 0; c < n_cam; ++c)
    obs[c] =
        usable_observations(blobs.cameras[c], cameras_[c], c, config_.max_blobs_per_camera, &notes);
  // Every camera's blobs travel with the candidates, so that the pose stage can use LEDs seen by
  // one camera only; a camera whose blobs were ignored is marked not ok.
  out.images.resize(n_cam);
  for (int c = 0; c < n_cam; ++c) {
    const CameraBlobs& cb = blobs.cameras[c];
    if (cb.ok && static_cast<int>(cb.blobs.size()) <= config_.max_blobs_per_camera)
      out.images[c] = cb;
    else
      out.images[c].ok = false;
  }

  // Every pair of compatible colour under the epipolar limit (thesis Fig. 4.12).
  std::vector<KeyedCandidate> found;
  for (int i = 0; i < n_cam; ++i) {
    for (int j = i + 1; j < n_cam; ++j) {
      for (const Observation& a : obs[i]) {
        for (const Observation& b : obs[j]) {
          int colour = -1, alt = -1;
          if (!compatible(a.colour, b.colour, &colour, &alt)) continue;
          if (symmetric_epipolar_distance_px(F_[i][j], a.ideal_px, b.ideal_px) >
              config_.threshold_px)
            continue;
          KeyedCandidate k;
          if (candidate_of(obs, {{i, &a}, {j, &b}}, colour, alt, &k)) found.push_back(std::move(k));
        }
      }
    }
  }
  out.candidates = keep_largest_view_sets(std::move(found));
  const size_t n_found = out.candidates.size();
  if (!cap_candidates(&out.candidates, config_.max_candidates))
    notes.push_back(std::to_string(n_found) + " candidates, more than max_candidates " +
                    std::to_string(config_.max_candidates) + ": the worst residuals dropped");
  for (const std::string& s : notes) out.status += (out.status.empty() ? "" : "; ") + s;
  return out;
}

}  // namespace mimic::epipolar
