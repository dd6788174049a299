#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>

#include "mimic/geometry/kabsch.hpp"
#include "mimic/geometry/sphere_fit.hpp"
#include "mimic/marker_pose/hypotheses.hpp"
#include "mimic/marker_pose/pose_estimator.hpp"
#include "mimic/marker_pose/thesis.hpp"

namespace mimic::marker_pose {

namespace {

struct SearchSpace {
  const CandidateSet& set;
  std::vector<int> idx;  // selected candidates
  std::vector<uint64_t> conflict;
  const Eigen::Vector3d& P(int i) const { return set.candidates[idx[i]].position_mm; }
  int n() const { return static_cast<int>(idx.size()); }
};

struct SphereSearch {
  uint64_t mask = 0;  // the accepted set, 0: none
  SphereFit fit;
  bool capped = false;
  int fits = 0;
};

// Largest conflict-free subsets of `allowed` first (Table 4.2): the one whose algebraic sphere has
// the marker's radius and holds every point on its shell, lowest shell RMS at the largest size.
SphereSearch sphere_search(const SearchSpace& s, uint64_t allowed, double radius_mm,
                           const ThesisOptions& o, int min_leds) {
  SphereSearch out;
  double best_rms = std::numeric_limits<double>::infinity();
  long nodes = 0;
  const long max_nodes = 40L * o.max_fits;
  std::vector<int> pool;
  for (int i = 0; i < s.n(); ++i)
    if (allowed >> i & 1) pool.push_back(i);
  const int np = static_cast<int>(pool.size());
  std::vector<Eigen::Vector3d> pts;
  struct Node {
    int pos, count;
    uint64_t mask;
  };
  std::vector<Node> stack;
  for (int k = np; k >= min_leds && out.mask == 0 && !out.capped; --k) {
    stack.assign(1, {0, 0, 0});
    while (!stack.empty()) {
      const Node f = stack.back();
      stack.pop_back();
      if (++nodes > max_nodes || out.fits >= o.max_fits) {
        out.capped = true;
        break;
      }
      if (f.count == k) {
        ++out.fits;
        pts.clear();
        for (int i = 0; i < s.n(); ++i)
          if (f.mask >> i & 1) pts.push_back(s.P(i));
        const SphereFit fit = fit_sphere_algebraic(pts);
        if (fit.ok && std::abs(fit.radius_mm - radius_mm) <= o.radius_tol_mm &&
            fit.shell_max_mm <= o.shell_tol_mm && fit.shell_rms_mm < best_rms) {
          best_rms = fit.shell_rms_mm;
          out.mask = f.mask;
          out.fit = fit;
        }
        continue;
      }
      if (np - f.pos < k - f.count) continue;
      const int c = pool[f.pos];
      // "exclude" first on the stack so that "include" (lower residuals first) runs first.
      if (np - f.pos - 1 >= k - f.count) stack.push_back({f.pos + 1, f.count, f.mask});
      if (!(s.conflict[c] & f.mask))
        stack.push_back({f.pos + 1, f.count + 1, f.mask | uint64_t{1} << c});
    }
  }
  return out;
}

// Not in the thesis: many ghost candidates make the exhaustive search exponential. Every
// conflict-free triple within a diameter gives the two centres of radius R through it; the
// candidates on the shell of the centre with most of them.
uint64_t radius_consensus(const SearchSpace& s, double R, double tol, int* count_out) {
  int best_count = 0;
  uint64_t best = 0;
  const int n = s.n();
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (s.conflict[a] >> b & 1) continue;
      const Eigen::Vector3d &A = s.P(a), &B = s.P(b);
      if ((A - B).norm() > 2 * R + tol) continue;
      for (int c = b + 1; c < n; ++c) {
        if ((s.conflict[a] | s.conflict[b]) >> c & 1) continue;
        const Eigen::Vector3d& Cc = s.P(c);
        if ((A - Cc).norm() > 2 * R + tol || (B - Cc).norm() > 2 * R + tol) continue;
        // Circumcentre of the triangle and its radius.
        const Eigen::Vector3d u = B - A, v = Cc - A, w = u.cross(v);
        const double w2 = w.squaredNorm();
        if (w2 < 1e-6) continue;
        const Eigen::Vector3d cc =
            A + (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u)) / (2 * w2);
        const double rho2 = (cc - A).squaredNorm();
        if (rho2 > R * R) continue;
        const double h = std::sqrt(R * R - rho2);
        for (double sgn : {-1.0, 1.0}) {
          const Eigen::Vector3d centre = cc + sgn * h * w / std::sqrt(w2);
          uint64_t in = 0;
          int count = 0;
          for (int i = 0; i < n; ++i)
            if (std::abs((s.P(i) - centre).norm() - R) <= tol) {
              in |= uint64_t{1} << i;
              ++count;
            }
          if (count > best_count) best_count = count, best = in;
        }
      }
    }
  *count_out = best_count;
  return best;
}

// The sphere search on every candidate, and when its cap is hit, once more on the candidates of
// the known-radius consensus.
SphereSearch find_sphere(const SearchSpace& space, double R, const ThesisOptions& o, int min_leds) {
  const int n = space.n();
  const uint64_t all = n >= 64 ? ~uint64_t{0} : (uint64_t{1} << n) - 1;
  SphereSearch found = sphere_search(space, all, R, o, min_leds);
  if (found.mask == 0 && found.capped) {
    int count = 0;
    const uint64_t inliers = radius_consensus(space, R, o.shell_tol_mm, &count);
    if (count >= min_leds) {
      const int fits = found.fits;
      found = sphere_search(space, inliers, R, o, min_leds);
      found.capped = found.capped || found.mask == 0;
      found.fits += fits;
    }
  }
  return found;
}

// Points at the known LED spacing of each other are neighbours (§4.3.1.6).
std::vector<std::vector<int>> neighbour_graph(const std::vector<const Candidate*>& pts,
                                              double spacing_mm, double tol_mm) {
  const int m = static_cast<int>(pts.size());
  std::vector<std::vector<int>> nb(m);
  for (int a = 0; a < m; ++a)
    for (int b = a + 1; b < m; ++b)
      if (std::abs((pts[a]->position_mm - pts[b]->position_mm).norm() - spacing_mm) <= tol_mm)
        nb[a].push_back(b), nb[b].push_back(a);
  return nb;
}

struct StarHypothesis {
  RigidPose pose;
  std::vector<int> led_of;  // per accepted point
  int score = 0;
  double rms_mm = 0.0;
};

struct StarContext {
  const MarkerGeometry& marker;
  const std::vector<std::vector<int>>& neighbours;
  std::span<const PinholeCamera> cameras;
  const ThesisOptions& o;
  std::vector<const Candidate*> pts;  // the points on the sphere
  double cos_limit = 0.0;
};

// An identification is impossible when a camera that saw the point faces the LED's back.
bool possible(const StarContext& s, const RigidPose& h, int point, int led) {
  const Eigen::Vector3d w = h.R * s.marker.position_mm[led] + h.t;
  const Eigen::Vector3d normal = h.R * s.marker.normal[led];
  for (const auto& v : s.pts[point]->views) {
    if (v.camera < 0 || v.camera >= static_cast<int>(s.cameras.size())) return false;
    if (normal.dot((s.cameras[v.camera].centre_world_mm - w).normalized()) < s.cos_limit)
      return false;
  }
  return true;
}

// Propagation: every point to the nearest predicted LED of a compatible colour.
void propagate(const StarContext& s, StarHypothesis& h) {
  const int m = static_cast<int>(s.pts.size());
  const int n_led = s.marker.size();
  h.led_of.assign(m, -1);
  std::vector<int> owner(n_led, -1);
  std::vector<double> owner_d(n_led, 1e300);
  for (int p = 0; p < m; ++p) {
    int best = -1;
    double best_d = s.o.ident_tol_mm;
    for (int l = 0; l < n_led; ++l) {
      if (!s.marker.candidate_compatible(l, *s.pts[p])) continue;
      const double d =
          (h.pose.R * s.marker.position_mm[l] + h.pose.t - s.pts[p]->position_mm).norm();
      if (d < best_d) best_d = d, best = l;
    }
    if (best < 0 || !possible(s, h.pose, p, best)) continue;
    if (owner[best] >= 0) {
      if (owner_d[best] <= best_d) continue;
      h.led_of[owner[best]] = -1;
    }
    owner[best] = p;
    owner_d[best] = best_d;
    h.led_of[p] = best;
  }
  h.score = static_cast<int>(
      std::count_if(h.led_of.begin(), h.led_of.end(), [](int l) { return l >= 0; }));
}

bool refit(const StarContext& s, StarHypothesis& h) {
  std::vector<Eigen::Vector3d> from, to;
  for (size_t p = 0; p < s.pts.size(); ++p)
    if (h.led_of[p] >= 0) {
      from.push_back(s.marker.position_mm[h.led_of[p]]);
      to.push_back(s.pts[p]->position_mm);
    }
  const RigidFit f = kabsch(from, to);
  if (!f.ok) return false;
  h.pose = {f.R, f.t};
  h.rms_mm = f.rms;
  return true;
}

// A seed (points matched to LEDs) -> Kabsch -> propagate, refit, propagate, refit.
void consider_seed(const StarContext& s, const std::vector<int>& points,
                   const std::vector<int>& leds, std::vector<StarHypothesis>* kept,
                   int* hypotheses) {
  std::vector<Eigen::Vector3d> from, to;
  for (size_t i = 0; i < points.size(); ++i) {
    from.push_back(s.marker.position_mm[leds[i]]);
    to.push_back(s.pts[points[i]]->position_mm);
  }
  const RigidFit f = kabsch(from, to);
  if (!f.ok || f.rms > s.o.spacing_tol_mm) return;
  ++*hypotheses;
  StarHypothesis h;
  h.pose = {f.R, f.t};
  for (int round = 0; round < 2; ++round) {
    propagate(s, h);
    if (h.score < 3 || !refit(s, h)) return;
  }
  kept->push_back(std::move(h));
}

// Every point with `arms` neighbours (every subset of them) against every colour-compatible
// model star and every assignment of the arms (§4.3.1.6).
void star_seeds(const StarContext& s, const std::vector<std::vector<int>>& nb, size_t arms,
                std::vector<StarHypothesis>* kept, int* hypotheses, bool* any_star) {
  const int m = static_cast<int>(s.pts.size());
  for (int c = 0; c < m; ++c) {
    const auto& N = nb[c];
    if (N.size() < arms) continue;
    std::vector<int> comb(N.size(), 0), sel;
    std::fill(comb.begin(), comb.begin() + arms, 1);
    std::sort(comb.begin(), comb.end(), std::greater<int>());
    do {
      sel.clear();
      for (size_t i = 0; i < N.size(); ++i)
        if (comb[i]) sel.push_back(N[i]);
      for (int l = 0; l < s.marker.size(); ++l) {
        if (!s.marker.candidate_compatible(l, *s.pts[c])) continue;
        const auto& ln = s.neighbours[l];
        if (ln.size() < arms) continue;
        std::vector<int> perm(ln.size());
        std::iota(perm.begin(), perm.end(), 0);
        do {
          bool ok = true;
          for (size_t a = 0; a < arms && ok; ++a)
            ok = s.marker.candidate_compatible(ln[perm[a]], *s.pts[sel[a]]);
          if (!ok) continue;
          *any_star = true;
          std::vector<int> sp = {c}, sl = {l};
          for (size_t a = 0; a < arms; ++a) sp.push_back(sel[a]), sl.push_back(ln[perm[a]]);
          consider_seed(s, sp, sl, kept, hypotheses);
        } while (std::next_permutation(perm.begin(), perm.end()));
      }
    } while (std::prev_permutation(comb.begin(), comb.end()));
  }
}

// The hypothesis explaining the most LEDs (ties: the smaller residual), and the most LEDs that a
// hypothesis of another pose (beyond 5 deg or 10 mm) explains, -1 when there is none: equal counts
// make the frame ambiguous.
std::pair<const StarHypothesis*, int> best_and_rival(const std::vector<StarHypothesis>& kept) {
  const StarHypothesis* best = &kept[0];
  for (const auto& h : kept)
    if (h.score > best->score || (h.score == best->score && h.rms_mm < best->rms_mm)) best = &h;
  int rival = -1;
  for (const auto& h : kept)
    if (rotation_angle_deg(h.pose.R, best->pose.R) > 5.0 || (h.pose.t - best->pose.t).norm() > 10.0)
      rival = std::max(rival, h.score);
  return {best, rival};
}

// Why no star hypothesis survived.
std::string no_star_text(bool any_complete_star, bool partial_stars, int points) {
  if (!any_complete_star && !partial_stars)
    return "no complete star (an LED and its three neighbours) among " + std::to_string(points) +
           " points on the sphere";
  return "no identification of the " + std::to_string(points) +
         " points on the sphere is consistent with the marker";
}

}  // namespace

ThesisIdentification identify_thesis(const CandidateSet& set, const MarkerGeometry& marker,
                                     const std::vector<std::vector<int>>& neighbours,
                                     double spacing_mm, std::span<const PinholeCamera> cameras,
                                     const ThesisOptions& o) {
  ThesisIdentification out;
  out.led_of.assign(set.candidates.size(), -1);
  auto lost = [&](LostReason r, std::string why) {
    out.reason = r;
    out.detail = std::move(why);
    return out;
  };
  const int min_leds = std::max(4, o.min_leds);
  SearchSpace space{set, select_candidates(set, o.max_candidates), {}};
  const int n = space.n();
  if (n < min_leds) {
    return lost(n == 0 ? LostReason::no_input : LostReason::few_leds,
                "only " + std::to_string(n) + " LED candidates, at least " +
                    std::to_string(min_leds) + " needed");
  }
  space.conflict = conflict_masks(set, space.idx);

  // --- sphere search (§4.3.1.5), the known-radius consensus when capped ---
  const double R = marker.radius_mm;
  const SphereSearch found = find_sphere(space, R, o, min_leds);
  out.fits = found.fits;
  if (found.mask == 0) {
    if (found.capped)
      return lost(LostReason::search_cap, "sphere search cap reached (" +
                                              std::to_string(o.max_fits) + " fits, " +
                                              std::to_string(n) + " candidates)");
    return lost(LostReason::no_match,
                "no set of " + std::to_string(min_leds) + " or more of the " + std::to_string(n) +
                    " candidates lies on a sphere of radius " + std::to_string(R) + " mm");
  }

  // --- stars on the accepted points (§4.3.1.6) ---
  StarContext s{marker, neighbours, cameras, o, {}, 0.0};
  std::vector<int> S;
  for (int i = 0; i < n; ++i)
    if (found.mask >> i & 1)
      S.push_back(space.idx[i]), s.pts.push_back(&set.candidates[space.idx[i]]);
  s.cos_limit = std::cos(std::min(90.0, marker.emission_half_angle_deg + o.visibility_margin_deg) *
                         M_PI / 180.0);
  const int m = static_cast<int>(S.size());
  const std::vector<std::vector<int>> nb = neighbour_graph(s.pts, spacing_mm, o.spacing_tol_mm);
  std::vector<StarHypothesis> kept;
  bool any_complete_star = false, any_partial = false;
  star_seeds(s, nb, 3, &kept, &out.hypotheses, &any_complete_star);
  if (kept.empty() && o.partial_stars) star_seeds(s, nb, 2, &kept, &out.hypotheses, &any_partial);
  if (kept.empty())
    return lost(LostReason::no_match, no_star_text(any_complete_star, o.partial_stars, m));
  const auto [best, rival] = best_and_rival(kept);
  if (best->score < min_leds)
    return lost(LostReason::few_leds, "only " + std::to_string(best->score) +
                                          " LEDs identified, at least " + std::to_string(min_leds) +
                                          " needed");
  if (rival >= best->score)
    return lost(LostReason::ambiguous,
                "two orientations explain " + std::to_string(best->score) + " LEDs each");

  // The thesis pose: sphere centre of the identified LEDs, Kabsch rotation.
  std::vector<Eigen::Vector3d> idp;
  for (int p = 0; p < m; ++p)
    if (best->led_of[p] >= 0) {
      out.led_of[S[p]] = best->led_of[p];
      idp.push_back(s.pts[p]->position_mm);
    }
  const SphereFit sphere = fit_sphere_algebraic(idp);
  out.sphere_ok = sphere.ok;
  out.sphere_centre_mm = sphere.centre_mm;
  out.kabsch_pose = best->pose;
  out.ok = true;
  return out;
}

}  // namespace mimic::marker_pose
