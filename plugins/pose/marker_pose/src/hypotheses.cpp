#include "mimic/marker_pose/hypotheses.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "mimic/geometry/kabsch.hpp"

namespace mimic::marker_pose {

std::vector<int> select_candidates(const CandidateSet& set, int max_candidates) {
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(set.candidates.size()); ++i) {
    const Candidate& c = set.candidates[i];
    if (c.position_mm.allFinite() && !c.views.empty()) idx.push_back(i);
  }
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return set.candidates[a].residual_px < set.candidates[b].residual_px;
  });
  const int cap = std::clamp(max_candidates, 0, 63);
  if (static_cast<int>(idx.size()) > cap) idx.resize(cap);
  return idx;
}

std::vector<uint64_t> conflict_masks(const CandidateSet& set, std::span<const int> selected) {
  const int n = static_cast<int>(selected.size());
  std::vector<uint64_t> conflict(n, 0);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      bool share = false;
      for (const auto& x : set.candidates[selected[a]].views)
        for (const auto& y : set.candidates[selected[b]].views)
          share |= (x.camera == y.camera && x.blob == y.blob);
      if (share) {
        conflict[a] |= uint64_t{1} << b;
        conflict[b] |= uint64_t{1} << a;
      }
    }
  return conflict;
}

namespace {

// Orthonormal frame of a triangle: x along p1 - p0, z normal to its plane.
Eigen::Matrix3d triad(const std::array<Eigen::Vector3d, 3>& p) {
  const Eigen::Vector3d x = (p[1] - p[0]).normalized();
  const Eigen::Vector3d z = x.cross(p[2] - p[0]).normalized();
  Eigen::Matrix3d F;
  F.col(0) = x;
  F.col(1) = z.cross(x);
  F.col(2) = z;
  return F;
}

bool seed_possible(const RigidPose& pose, const MarkerGeometry& marker, int led,
                   const Candidate& cand, std::span<const PinholeCamera> cameras,
                   const VisibilityOptions& vis) {
  const Eigen::Vector3d w = pose.R * marker.position_mm[led] + pose.t;
  const Eigen::Vector3d n = pose.R * marker.normal[led];
  for (const BlobRef& v : cand.views) {
    if (v.camera < 0 || v.camera >= static_cast<int>(cameras.size())) return false;
    if (led_visibility(w, n, cameras[v.camera].centre_world_mm, marker.emission_half_angle_deg,
                       vis) == Visibility::hidden)
      return false;
  }
  return true;
}

}  // namespace

RigidPose triad_transform(const std::array<Eigen::Vector3d, 3>& marker_mm,
                          const std::array<Eigen::Vector3d, 3>& world_mm) {
  RigidPose p;
  p.R = triad(world_mm) * triad(marker_mm).transpose();
  const Eigen::Vector3d cm = (marker_mm[0] + marker_mm[1] + marker_mm[2]) / 3.0;
  const Eigen::Vector3d cw = (world_mm[0] + world_mm[1] + world_mm[2]) / 3.0;
  p.t = cw - p.R * cm;
  return p;
}

HypothesisSet triple_hypotheses(const MarkerGeometry& marker, const CandidateSet& set,
                                std::span<const int> selected, std::span<const uint64_t> conflicts,
                                std::span<const PinholeCamera> cameras,
                                const HypothesisOptions& options) {
  HypothesisSet out;
  const int n = static_cast<int>(selected.size());
  const int n_led = marker.size();
  const double tol = options.distance_tol_mm;
  const double max_d = 2.0 * marker.radius_mm + tol;
  auto P = [&](int i) -> const Eigen::Vector3d& { return set.candidates[selected[i]].position_mm; };
  auto C = [&](int i) -> const Candidate& { return set.candidates[selected[i]]; };
  // LEDs of a compatible colour per selected candidate.
  std::vector<std::vector<int>> leds_of(n);
  for (int i = 0; i < n; ++i)
    for (int l = 0; l < n_led; ++l)
      if (marker.candidate_compatible(l, C(i))) leds_of[i].push_back(l);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (conflicts[a] >> b & 1) continue;
      const double dab = (P(a) - P(b)).norm();
      if (dab > max_d || dab < tol) continue;
      for (int c = b + 1; c < n; ++c) {
        if ((conflicts[a] | conflicts[b]) >> c & 1) continue;
        const double dac = (P(a) - P(c)).norm(), dbc = (P(b) - P(c)).norm();
        if (dac > max_d || dbc > max_d) continue;
        // Near-collinear triples fix no rotation about their line.
        if ((P(b) - P(a)).cross(P(c) - P(a)).norm() < 0.05 * dab * std::max(dac, dbc)) continue;
        for (int i : leds_of[a])
          for (int j : leds_of[b]) {
            if (j == i || std::abs(marker.distance_mm(i, j) - dab) > tol) continue;
            for (int k : leds_of[c]) {
              if (k == i || k == j || std::abs(marker.distance_mm(i, k) - dac) > tol ||
                  std::abs(marker.distance_mm(j, k) - dbc) > tol)
                continue;
              Hypothesis h;
              h.points = {a, b, c};
              h.leds = {i, j, k};
              h.pose = triad_transform(
                  {marker.position_mm[i], marker.position_mm[j], marker.position_mm[k]},
                  {P(a), P(b), P(c)});
              // A mirrored triple has the same side lengths: its third point lands on the other
              // side of the plane.
              if ((h.pose.R * marker.position_mm[k] + h.pose.t - P(c)).norm() > 2.0 * tol) continue;
              if (!seed_possible(h.pose, marker, i, C(a), cameras, options.visibility) ||
                  !seed_possible(h.pose, marker, j, C(b), cameras, options.visibility) ||
                  !seed_possible(h.pose, marker, k, C(c), cameras, options.visibility))
                continue;
              if (static_cast<int>(out.items.size()) >= options.max_hypotheses) {
                out.capped = true;
                return out;
              }
              out.items.push_back(h);
            }
          }
      }
    }
  return out;
}

std::vector<int> assign_candidates(const RigidPose& pose, const MarkerGeometry& marker,
                                   const CandidateSet& set, std::span<const int> selected,
                                   double tol_mm) {
  const int n = static_cast<int>(selected.size());
  const int n_led = marker.size();
  std::vector<int> led_of(n, -1);
  std::vector<int> owner(n_led, -1);
  std::vector<double> owner_d(n_led, 0.0);
  for (int p = 0; p < n; ++p) {
    const Candidate& c = set.candidates[selected[p]];
    int best = -1;
    double best_d = tol_mm;
    for (int l = 0; l < n_led; ++l) {
      if (!marker.candidate_compatible(l, c)) continue;
      const double d = (pose.R * marker.position_mm[l] + pose.t - c.position_mm).norm();
      if (d < best_d) {
        best_d = d;
        best = l;
      }
    }
    if (best < 0) continue;
    if (owner[best] >= 0) {
      if (owner_d[best] <= best_d) continue;
      led_of[owner[best]] = -1;
    }
    owner[best] = p;
    owner_d[best] = best_d;
    led_of[p] = best;
  }
  return led_of;
}

std::array<int, 2> indistinguishable_leds(const MarkerGeometry& marker) {
  const int n = marker.size();
  if (n < 3) return {-1, -1};
  // A reference triple: LED 0 and the two LEDs that make the best-conditioned triangle with it.
  int r1 = -1, r2 = -1;
  double best_area = 0.0;
  for (int j = 1; j < n; ++j)
    for (int k = j + 1; k < n; ++k) {
      const double area = (marker.position_mm[j] - marker.position_mm[0])
                              .cross(marker.position_mm[k] - marker.position_mm[0])
                              .norm();
      if (area > best_area) best_area = area, r1 = j, r2 = k;
    }
  if (r1 < 0 || best_area < 1e-6) return {-1, -1};
  const double tol = 1e-3 * std::max(1.0, marker.radius_mm);
  // Any symmetry maps the reference triple onto an LED triple of equal colours and sides.
  for (int i = 0; i < n; ++i) {
    if (marker.colour[i] != marker.colour[0]) continue;
    for (int j = 0; j < n; ++j) {
      if (j == i || marker.colour[j] != marker.colour[r1] ||
          std::abs(marker.distance_mm(i, j) - marker.distance_mm(0, r1)) > tol)
        continue;
      for (int k = 0; k < n; ++k) {
        if (k == i || k == j || marker.colour[k] != marker.colour[r2] ||
            std::abs(marker.distance_mm(i, k) - marker.distance_mm(0, r2)) > tol ||
            std::abs(marker.distance_mm(j, k) - marker.distance_mm(r1, r2)) > tol)
          continue;
        if (i == 0 && j == r1 && k == r2) continue;
        const RigidPose s =
            triad_transform({marker.position_mm[0], marker.position_mm[r1], marker.position_mm[r2]},
                            {marker.position_mm[i], marker.position_mm[j], marker.position_mm[k]});
        bool symmetric = true;
        for (int l = 0; l < n && symmetric; ++l) {
          const Eigen::Vector3d q = s.R * marker.position_mm[l] + s.t;
          bool found = false;
          for (int m = 0; m < n && !found; ++m)
            found =
                marker.colour[m] == marker.colour[l] && (marker.position_mm[m] - q).norm() <= tol;
          symmetric = found;
        }
        if (!symmetric) continue;
        if (i != 0) return {0, i};
        return j != r1 ? std::array<int, 2>{r1, j} : std::array<int, 2>{r2, k};
      }
    }
  }
  return {-1, -1};
}

}  // namespace mimic::marker_pose
