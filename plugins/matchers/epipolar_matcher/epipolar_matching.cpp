#include "epipolar_matching.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mimic/geometry/epipolar.hpp"
#include "mimic/geometry/triangulation.hpp"

namespace mimic::epipolar {

namespace {

struct Obs {
  int blob = 0;
  int colour = 0;
  Eigen::Vector2d pixel_px;    // as detected (distorted)
  Eigen::Vector2d ideal_px;    // undistorted, through K
  Eigen::Vector2d normalised;  // undistorted, K^-1 applied
};

struct View {
  int camera = 0;
  const Obs* obs = nullptr;
};

Eigen::Vector2d pinhole_px(const CameraModel& c, const Eigen::Vector3d& X, bool* in_front) {
  const Eigen::Vector3d xc = c.R * X + c.t;
  *in_front = xc.z() > 0.0;
  return (c.K * (xc / xc.z())).head<2>();
}

}  // namespace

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

bool Matcher::compatible(int a, int b, int* colour, int* alt_colour) const {
  if (a < 0 || b < 0) return false;
  if (a == b) {
    *colour = a;
    *alt_colour = -1;
    for (const auto& [truth, read_as] : config_.confusable) {
      if (read_as == a) *alt_colour = truth;  // both images may have read the LED wrongly
    }
    return true;
  }
  for (const auto& [truth, read_as] : config_.confusable) {
    if ((a == truth && b == read_as) || (a == read_as && b == truth)) {
      *colour = truth;  // only the true colour can be read as the other, not the reverse
      *alt_colour = -1;
      return true;
    }
  }
  return false;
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
  auto note = [&](const std::string& s) {
    if (!out.status.empty()) out.status += "; ";
    out.status += s;
  };

  // Usable observations per camera: finite centroid inside the image, a known colour.
  std::vector<std::vector<Obs>> obs(n_cam);
  out.images.resize(n_cam);
  for (int c = 0; c < n_cam; ++c) {
    const CameraBlobs& cb = blobs.cameras[c];
    const CameraModel& cam = cameras_[c];
    out.images[c].ok = false;
    if (!cb.ok) {
      note("camera " + std::to_string(c) + ": " + (cb.status.empty() ? "no frame" : cb.status));
      continue;
    }
    if (static_cast<int>(cb.blobs.size()) > config_.max_blobs_per_camera) {
      note("camera " + std::to_string(c) + ": " + std::to_string(cb.blobs.size()) +
           " blobs, more than max_blobs_per_camera " +
           std::to_string(config_.max_blobs_per_camera) + ", ignored");
      continue;
    }
    out.images[c] = cb;
    int bad = 0;
    for (int b = 0; b < static_cast<int>(cb.blobs.size()); ++b) {
      const Blob& blob = cb.blobs[b];
      const bool finite = std::isfinite(blob.u_px) && std::isfinite(blob.v_px);
      const bool inside =
          finite && (cam.width <= 0 || (blob.u_px >= -0.5 && blob.u_px <= cam.width - 0.5 &&
                                        blob.v_px >= -0.5 && blob.v_px <= cam.height - 0.5));
      if (!inside) {
        ++bad;
        continue;
      }
      if (blob.colour < 0) continue;
      Obs o;
      o.blob = b;
      o.colour = blob.colour;
      o.pixel_px = {blob.u_px, blob.v_px};
      o.normalised = undistort_normalised(cam, o.pixel_px);
      o.ideal_px = (cam.K * o.normalised.homogeneous()).head<2>();
      if (!o.normalised.allFinite()) {
        ++bad;
        continue;
      }
      obs[c].push_back(o);
    }
    if (bad > 0) {
      note("camera " + std::to_string(c) + ": " + std::to_string(bad) +
           " blobs with a NaN or out-of-image centroid dropped");
    }
  }

  std::vector<Matrix34d> Rt(n_cam);
  for (int c = 0; c < n_cam; ++c) {
    Rt[c].leftCols<3>() = cameras_[c].R;
    Rt[c].col(3) = cameras_[c].t;
  }
  // Triangulates the views; returns false when degenerate, behind a camera, or the residual is
  // above the threshold.
  auto solve = [&](const std::vector<View>& views, Eigen::Vector3d* X, double* rms) {
    Matrix34d P[16];
    Eigen::Vector2d x[16];
    const size_t n = std::min<size_t>(views.size(), 16);
    for (size_t i = 0; i < n; ++i) {
      P[i] = Rt[views[i].camera];
      x[i] = views[i].obs->normalised;
    }
    const Triangulation t = triangulate_linear(std::span<const Matrix34d>(P, n),
                                               std::span<const Eigen::Vector2d>(x, n));
    if (!t.ok) return false;
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      bool front = false;
      const Eigen::Vector2d p = pinhole_px(cameras_[views[i].camera], t.point, &front);
      if (!front) return false;
      sum += (p - views[i].obs->ideal_px).squaredNorm();
    }
    *X = t.point;
    *rms = std::sqrt(sum / static_cast<double>(n));
    return *rms <= config_.threshold_px;
  };

  struct Raw {
    Candidate cand;
    std::vector<std::pair<int, int>> key;  // (camera, blob), sorted
  };
  std::vector<Raw> raw;
  for (int i = 0; i < n_cam; ++i) {
    for (int j = i + 1; j < n_cam; ++j) {
      const Eigen::Matrix3d& F = F_[i][j];
      for (const Obs& a : obs[i]) {
        for (const Obs& b : obs[j]) {
          int colour = -1, alt = -1;
          if (!compatible(a.colour, b.colour, &colour, &alt)) continue;
          if (symmetric_epipolar_distance_px(F, a.ideal_px, b.ideal_px) > config_.threshold_px)
            continue;
          std::vector<View> views = {{i, &a}, {j, &b}};
          Eigen::Vector3d X;
          double rms = 0.0;
          if (!solve(views, &X, &rms)) continue;
          // N > 2: every other camera whose closest compatible blob reprojects near the point.
          if (n_cam > 2) {
            std::vector<View> ext = views;
            for (int k = 0; k < n_cam; ++k) {
              if (k == i || k == j) continue;
              bool front = false;
              const Eigen::Vector2d p = pinhole_px(cameras_[k], X, &front);
              if (!front) continue;
              const Obs* best = nullptr;
              double best_d = 2.0 * config_.threshold_px;
              for (const Obs& o : obs[k]) {
                int c2 = -1, a2 = -1;
                if (!compatible(colour, o.colour, &c2, &a2) &&
                    !(alt >= 0 && compatible(alt, o.colour, &c2, &a2)))
                  continue;
                const double d = (o.ideal_px - p).norm();
                if (d < best_d) {
                  best_d = d;
                  best = &o;
                }
              }
              if (best) ext.push_back({k, best});
            }
            if (ext.size() > views.size()) {
              std::sort(ext.begin(), ext.end(),
                        [](const View& l, const View& r) { return l.camera < r.camera; });
              Eigen::Vector3d X2;
              double rms2 = 0.0;
              if (solve(ext, &X2, &rms2)) {
                views = ext;
                X = X2;
                rms = rms2;
              }
            }
          }
          Raw r;
          r.cand.position_mm = X;
          r.cand.residual_px = rms;
          r.cand.colour = colour;
          r.cand.alt_colour = alt;
          for (const View& v : views) {
            // A colour read differently in a third view narrows the LED's colour.
            if (v.obs->colour != colour && v.obs->colour != alt) {
              int c3 = -1, a3 = -1;
              if (compatible(colour, v.obs->colour, &c3, &a3)) {
                r.cand.colour = c3;
                r.cand.alt_colour = -1;
              }
            }
            r.cand.views.push_back(
                {v.camera, v.obs->blob, v.obs->pixel_px.x(), v.obs->pixel_px.y()});
            r.key.emplace_back(v.camera, v.obs->blob);
          }
          raw.push_back(std::move(r));
        }
      }
    }
  }

  // The same LED found from several pairs: keep one per view set, and drop a view set that is a
  // strict subset of another (the pair match that a third camera extended).
  std::sort(raw.begin(), raw.end(), [](const Raw& l, const Raw& r) { return l.key < r.key; });
  raw.erase(std::unique(raw.begin(), raw.end(),
                        [](const Raw& l, const Raw& r) { return l.key == r.key; }),
            raw.end());
  std::vector<bool> drop(raw.size(), false);
  if (n_cam > 2) {
    for (size_t a = 0; a < raw.size(); ++a) {
      for (size_t b = 0; b < raw.size() && !drop[a]; ++b) {
        if (a == b || raw[b].key.size() <= raw[a].key.size()) continue;
        if (std::includes(raw[b].key.begin(), raw[b].key.end(), raw[a].key.begin(),
                          raw[a].key.end()))
          drop[a] = true;
      }
    }
  }
  for (size_t a = 0; a < raw.size(); ++a) {
    if (!drop[a]) out.candidates.push_back(std::move(raw[a].cand));
  }
  if (static_cast<int>(out.candidates.size()) > config_.max_candidates) {
    std::stable_sort(
        out.candidates.begin(), out.candidates.end(),
        [](const Candidate& l, const Candidate& r) { return l.residual_px < r.residual_px; });
    note(std::to_string(out.candidates.size()) + " candidates, more than max_candidates " +
         std::to_string(config_.max_candidates) + ": the worst residuals dropped");
    out.candidates.resize(config_.max_candidates);
  }
  return out;
}

}  // namespace mimic::epipolar
