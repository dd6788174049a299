#include "marker_pose_estimation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>

#include "mimic/geometry/kabsch.hpp"
#include "mimic/geometry/sphere_fit.hpp"

namespace mimic::pose {

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double th = w.norm();
  if (th < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

double rotation_angle_deg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  const double c = std::clamp(((A.transpose() * B).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / kPi;
}

bool colour_ok(int led_colour, const Candidate& c) {
  return c.colour == led_colour || c.alt_colour == led_colour;
}

struct Hypothesis {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  std::vector<int> led_of;  // per point of the accepted set: LED index or -1
  int score = 0;
  double rms_mm = 0.0;
};

struct Observation {
  Eigen::Vector3d x_marker;
  int camera = 0;
  Eigen::Vector2d normalised;  // undistorted observation
  int point = 0;               // index into the identified set
};

}  // namespace

double orientation_error_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double d = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return 2.0 * std::acos(d) * 180.0 / kPi;
}

PoseEstimator::PoseEstimator(MarkerModel marker, std::vector<CameraModel> cameras,
                             PoseConfig config)
    : marker_(std::move(marker)), cameras_(std::move(cameras)), config_(config) {
  if (marker_.leds.size() < 4) {
    throw std::runtime_error("marker '" + marker_.name + "' has " +
                             std::to_string(marker_.leds.size()) +
                             " LEDs; the pose needs at least four");
  }
  neighbours_.resize(marker_.leds.size());
  double sum = 0.0;
  int count = 0;
  for (size_t i = 0; i < marker_.leds.size(); ++i) {
    for (int id : marker_.leds[i].neighbours) {
      const int j = marker_.index_of(id);
      if (j < 0) continue;
      neighbours_[i].push_back(j);
      sum += (marker_.leds[i].position_mm - marker_.leds[j].position_mm).norm();
      ++count;
    }
  }
  if (count == 0) {
    throw std::runtime_error("marker '" + marker_.name + "' declares no LED neighbours");
  }
  spacing_mm_ = sum / count;
  for (const auto& c : cameras_) camera_centres_.push_back(c.centre_world_mm());
}

MarkerPose PoseEstimator::estimate(const CandidateSet& set, PoseDebug* debug) const {
  MarkerPose out;
  out.frame = set.frame;
  out.t_s = set.t_s;
  PoseDebug local;
  PoseDebug& dbg = debug ? *debug : local;
  dbg = PoseDebug{};
  dbg.led_of.assign(set.candidates.size(), -1);
  const std::string context = set.status.empty() ? "" : " (" + set.status + ")";
  auto lost = [&](const std::string& why) {
    out.status = PoseStatus::lost;
    out.lost_reason = why + context;
    return out;
  };
  const int min_leds = std::max(4, config_.min_leds);

  // --- candidates entering the search: finite, lowest residuals first, capped ---
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(set.candidates.size()); ++i) {
    const Candidate& c = set.candidates[i];
    if (c.position_mm.allFinite() && !c.views.empty()) idx.push_back(i);
  }
  if (static_cast<int>(idx.size()) < min_leds) {
    return lost("only " + std::to_string(idx.size()) + " LED candidates, at least " +
                std::to_string(min_leds) + " needed");
  }
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return set.candidates[a].residual_px < set.candidates[b].residual_px;
  });
  const int cap = std::min(config_.max_candidates, 63);
  if (static_cast<int>(idx.size()) > cap) idx.resize(cap);
  const int n = static_cast<int>(idx.size());

  // Two candidates sharing a blob exclude each other (an ambiguity of Fig. 4.12).
  std::vector<uint64_t> conflict(n, 0);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const auto& va = set.candidates[idx[a]].views;
      const auto& vb = set.candidates[idx[b]].views;
      bool share = false;
      for (const auto& x : va)
        for (const auto& y : vb) share |= (x.camera == y.camera && x.blob == y.blob);
      if (share) {
        conflict[a] |= uint64_t{1} << b;
        conflict[b] |= uint64_t{1} << a;
      }
    }
  }

  // --- sphere search, largest conflict-free sets first (Table 4.2) ---
  const double R_known = marker_.radius_mm;
  uint64_t best_mask = 0;
  SphereFit best_fit;
  bool capped = false;
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(n);
  // `allowed`: the candidates (bits of idx) the search may use.
  auto sphere_search = [&](uint64_t allowed) {
    best_mask = 0;
    capped = false;
    double best_rms = std::numeric_limits<double>::infinity();
    long nodes = 0;
    int fits = 0;
    const long max_nodes = 40L * config_.max_fits;
    std::vector<int> pool;
    for (int i = 0; i < n; ++i)
      if (allowed >> i & 1) pool.push_back(i);
    const int np = static_cast<int>(pool.size());
    for (int k = np; k >= min_leds && best_mask == 0 && !capped; --k) {
      // Depth-first choice of k of the pool with no conflicting pair.
      struct Frame {
        int pos;
        int count;
        uint64_t mask;
      };
      std::vector<Frame> stack = {{0, 0, 0}};
      while (!stack.empty() && !capped) {
        const Frame f = stack.back();
        stack.pop_back();
        if (++nodes > max_nodes) {
          capped = true;
          break;
        }
        if (f.count == k) {
          ++dbg.fits;
          if (++fits > config_.max_fits) {
            capped = true;
            break;
          }
          pts.clear();
          for (int i = 0; i < n; ++i)
            if (f.mask >> i & 1) pts.push_back(set.candidates[idx[i]].position_mm);
          const SphereFit fit = fit_sphere_algebraic(pts);
          if (fit.ok && std::abs(fit.radius_mm - R_known) <= config_.radius_tol_mm &&
              fit.shell_max_mm <= config_.shell_tol_mm && fit.shell_rms_mm < best_rms) {
            best_rms = fit.shell_rms_mm;
            best_mask = f.mask;
            best_fit = fit;
          }
          continue;
        }
        if (np - f.pos < k - f.count) continue;
        const int c = pool[f.pos];
        // Push "exclude" first so that "include" (lower residual candidates first) runs first.
        if (np - f.pos - 1 >= k - f.count) stack.push_back({f.pos + 1, f.count, f.mask});
        if (!(conflict[c] & f.mask))
          stack.push_back({f.pos + 1, f.count + 1, f.mask | uint64_t{1} << c});
      }
    }
  };
  const uint64_t all = n >= 64 ? ~uint64_t{0} : (uint64_t{1} << n) - 1;
  sphere_search(all);
  if (best_mask == 0 && capped) {
    // Not in the thesis: many ghost candidates (4 cameras, noise) make the exhaustive search
    // exponential. Consensus on the known radius first: every conflict-free triple within a
    // diameter gives the two centres of radius R through it; the centre with the most candidates
    // on its shell keeps those, and the thesis search runs again on them alone.
    int best_count = 0;
    uint64_t best_inliers = 0;
    const double tol = config_.shell_tol_mm;
    for (int a = 0; a < n; ++a) {
      const Eigen::Vector3d& A = set.candidates[idx[a]].position_mm;
      for (int b = a + 1; b < n; ++b) {
        if (conflict[a] >> b & 1) continue;
        const Eigen::Vector3d& B = set.candidates[idx[b]].position_mm;
        if ((A - B).norm() > 2 * R_known + tol) continue;
        for (int c = b + 1; c < n; ++c) {
          if ((conflict[a] | conflict[b]) >> c & 1) continue;
          const Eigen::Vector3d& Cc = set.candidates[idx[c]].position_mm;
          if ((A - Cc).norm() > 2 * R_known + tol || (B - Cc).norm() > 2 * R_known + tol) continue;
          // Circumcentre of the triangle and its radius.
          const Eigen::Vector3d u = B - A, v = Cc - A, w = u.cross(v);
          const double w2 = w.squaredNorm();
          if (w2 < 1e-6) continue;
          const Eigen::Vector3d cc =
              A + (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u)) / (2 * w2);
          const double rho2 = (cc - A).squaredNorm();
          if (rho2 > R_known * R_known) continue;
          const double h = std::sqrt(R_known * R_known - rho2);
          for (double sgn : {-1.0, 1.0}) {
            const Eigen::Vector3d centre = cc + sgn * h * w / std::sqrt(w2);
            uint64_t in = 0;
            int count = 0;
            for (int i = 0; i < n; ++i)
              if (std::abs((set.candidates[idx[i]].position_mm - centre).norm() - R_known) <= tol) {
                in |= uint64_t{1} << i;
                ++count;
              }
            if (count > best_count) {
              best_count = count;
              best_inliers = in;
            }
          }
        }
      }
    }
    if (best_count >= min_leds) sphere_search(best_inliers);
  }
  if (best_mask == 0) {
    if (capped) {
      return lost("sphere search cap reached (" + std::to_string(config_.max_fits) + " fits, " +
                  std::to_string(n) + " candidates)");
    }
    return lost("no set of " + std::to_string(min_leds) + " or more of the " + std::to_string(n) +
                " candidates lies on a sphere of radius " + std::to_string(R_known) + " mm");
  }
  dbg.sphere_centre_mm = best_fit.centre_mm;
  dbg.sphere_radius_mm = best_fit.radius_mm;

  // --- the accepted points and their neighbour matrix (known LED spacing) ---
  std::vector<int> S;  // candidate indices
  for (int i = 0; i < n; ++i)
    if (best_mask >> i & 1) S.push_back(idx[i]);
  const int m = static_cast<int>(S.size());
  auto P = [&](int i) -> const Eigen::Vector3d& { return set.candidates[S[i]].position_mm; };
  auto C = [&](int i) -> const Candidate& { return set.candidates[S[i]]; };
  std::vector<std::vector<int>> nb(m);
  for (int a = 0; a < m; ++a)
    for (int b = a + 1; b < m; ++b)
      if (std::abs((P(a) - P(b)).norm() - spacing_mm_) <= config_.spacing_tol_mm) {
        nb[a].push_back(b);
        nb[b].push_back(a);
      }

  const double cos_limit =
      std::cos(std::min(90.0, marker_.emission_half_angle_deg + config_.visibility_margin_deg) *
               kPi / 180.0);
  // An identification is impossible when a camera that saw the point faces the LED's back.
  auto possible = [&](const Eigen::Matrix3d& R, const Eigen::Vector3d& t, int point, int led) {
    const Eigen::Vector3d w = R * marker_.leds[led].position_mm + t;
    const Eigen::Vector3d normal = R * marker_.normal(led);
    for (const auto& v : C(point).views) {
      if (v.camera < 0 || v.camera >= static_cast<int>(cameras_.size())) return false;
      if (normal.dot((camera_centres_[v.camera] - w).normalized()) < cos_limit) return false;
    }
    return true;
  };
  // Propagation: every accepted point to the nearest predicted LED of a compatible colour.
  auto assign = [&](Hypothesis& h) {
    h.led_of.assign(m, -1);
    std::vector<int> owner(marker_.leds.size(), -1);
    std::vector<double> owner_d(marker_.leds.size(), 1e300);
    for (int p = 0; p < m; ++p) {
      int best = -1;
      double best_d = config_.ident_tol_mm;
      for (int l = 0; l < static_cast<int>(marker_.leds.size()); ++l) {
        if (!colour_ok(marker_.leds[l].colour, C(p))) continue;
        const double d = (h.R * marker_.leds[l].position_mm + h.t - P(p)).norm();
        if (d < best_d) {
          best_d = d;
          best = l;
        }
      }
      if (best < 0 || !possible(h.R, h.t, p, best)) continue;
      if (owner[best] >= 0) {
        if (owner_d[best] <= best_d) continue;
        h.led_of[owner[best]] = -1;
      }
      owner[best] = p;
      owner_d[best] = best_d;
      h.led_of[p] = best;
    }
    h.score = 0;
    for (int l : h.led_of) h.score += l >= 0;
  };
  auto refit = [&](Hypothesis& h) {
    std::vector<Eigen::Vector3d> from, to;
    for (int p = 0; p < m; ++p)
      if (h.led_of[p] >= 0) {
        from.push_back(marker_.leds[h.led_of[p]].position_mm);
        to.push_back(P(p));
      }
    const RigidFit f = kabsch(from, to);
    if (!f.ok) return false;
    h.R = f.R;
    h.t = f.t;
    h.rms_mm = f.rms;
    return true;
  };

  // --- identification: seeds -> hypotheses -> propagate -> best ---
  Hypothesis best;
  best.score = -1;
  int rival_score = -1;  // best score of a hypothesis with another rotation
  bool any_complete_star = false;
  std::vector<Hypothesis> kept;
  auto consider = [&](const std::vector<int>& seed_points, const std::vector<int>& seed_leds) {
    std::vector<Eigen::Vector3d> from, to;
    for (size_t i = 0; i < seed_points.size(); ++i) {
      from.push_back(marker_.leds[seed_leds[i]].position_mm);
      to.push_back(P(seed_points[i]));
    }
    const RigidFit f = kabsch(from, to);
    if (!f.ok || f.rms > config_.spacing_tol_mm) return;
    ++dbg.hypotheses;
    Hypothesis h;
    h.R = f.R;
    h.t = f.t;
    assign(h);
    if (h.score < 3 || !refit(h)) return;
    assign(h);
    if (h.score < 3 || !refit(h)) return;
    kept.push_back(h);
  };
  for (int pass = 0; pass < 2; ++pass) {
    // Pass 0: complete stars (thesis). Pass 1: partial stars, only when no complete star gave a
    // hypothesis.
    if (pass == 1 && (!config_.partial_stars || !kept.empty())) break;
    const size_t arms = pass == 0 ? 3 : 2;
    for (int c = 0; c < m; ++c) {
      if (nb[c].size() < arms) continue;
      const auto& N = nb[c];
      // every subset of `arms` neighbours
      std::vector<int> sel(arms);
      std::vector<int> comb(N.size(), 0);
      std::fill(comb.begin(), comb.begin() + arms, 1);
      std::sort(comb.begin(), comb.end(), std::greater<int>());
      do {
        sel.clear();
        for (size_t i = 0; i < N.size(); ++i)
          if (comb[i]) sel.push_back(N[i]);
        for (int l = 0; l < static_cast<int>(marker_.leds.size()); ++l) {
          if (!colour_ok(marker_.leds[l].colour, C(c))) continue;
          const auto& ln = neighbours_[l];
          if (ln.size() < arms) continue;
          // every injective assignment of the selected points to the LED's neighbours
          std::vector<int> perm(ln.size());
          std::iota(perm.begin(), perm.end(), 0);
          do {
            bool ok = true;
            for (size_t a = 0; a < arms && ok; ++a)
              ok = colour_ok(marker_.leds[ln[perm[a]]].colour, C(sel[a]));
            if (!ok) continue;
            if (pass == 0) any_complete_star = true;
            std::vector<int> sp = {c}, sl = {l};
            for (size_t a = 0; a < arms; ++a) {
              sp.push_back(sel[a]);
              sl.push_back(ln[perm[a]]);
            }
            consider(sp, sl);
          } while (std::next_permutation(perm.begin(), perm.end()));
        }
      } while (std::prev_permutation(comb.begin(), comb.end()));
    }
  }
  for (const auto& h : kept) {
    if (h.score > best.score || (h.score == best.score && h.rms_mm < best.rms_mm)) best = h;
  }
  for (const auto& h : kept) {
    if (rotation_angle_deg(h.R, best.R) > 5.0 || (h.t - best.t).norm() > 10.0)
      rival_score = std::max(rival_score, h.score);
  }
  if (best.score < 0) {
    if (!any_complete_star && !config_.partial_stars)
      return lost("no complete star (an LED and its three neighbours) among " + std::to_string(m) +
                  " points on the sphere");
    return lost("no identification of the " + std::to_string(m) +
                " points on the sphere is consistent with the marker");
  }
  if (best.score < min_leds) {
    return lost("only " + std::to_string(best.score) + " LEDs identified, at least " +
                std::to_string(min_leds) + " needed");
  }
  if (rival_score >= best.score) {
    return lost("ambiguous identification: two orientations explain " + std::to_string(best.score) +
                " LEDs each");
  }

  // --- thesis pose: sphere centre + Kabsch of the stand-by positions ---
  std::vector<int> pts_id, leds_id;
  for (int p = 0; p < m; ++p)
    if (best.led_of[p] >= 0) {
      pts_id.push_back(p);
      leds_id.push_back(best.led_of[p]);
      dbg.led_of[S[p]] = best.led_of[p];
    }
  std::vector<Eigen::Vector3d> idp;
  for (int p : pts_id) idp.push_back(P(p));
  const SphereFit sphere = fit_sphere_algebraic(idp);
  Eigen::Matrix3d R = best.R;
  Eigen::Vector3d t = sphere.ok ? sphere.centre_mm : best.t;

  // Observations of the identified LEDs.
  std::vector<Observation> obs;
  for (size_t k = 0; k < pts_id.size(); ++k) {
    for (const auto& v : C(pts_id[k]).views) {
      if (v.camera < 0 || v.camera >= static_cast<int>(cameras_.size())) continue;
      Observation o;
      o.x_marker = marker_.leds[leds_id[k]].position_mm;
      o.camera = v.camera;
      o.normalised = undistort_normalised(cameras_[v.camera], Eigen::Vector2d(v.u_px, v.v_px));
      o.point = static_cast<int>(k);
      if (o.normalised.allFinite()) obs.push_back(o);
    }
  }
  auto residual = [&](const Observation& o, const Eigen::Matrix3d& Rm, const Eigen::Vector3d& tm,
                      Eigen::Matrix<double, 2, 6>* J) -> Eigen::Vector2d {
    const CameraModel& cam = cameras_[o.camera];
    const Eigen::Vector3d xw_rot = Rm * o.x_marker;
    const Eigen::Vector3d Xc = cam.R * (xw_rot + tm) + cam.t;
    const double fx = cam.K(0, 0), fy = cam.K(1, 1);
    const double iz = 1.0 / Xc.z();
    const Eigen::Vector2d r(fx * (Xc.x() * iz - o.normalised.x()),
                            fy * (Xc.y() * iz - o.normalised.y()));
    if (J) {
      Eigen::Matrix<double, 2, 3> dpi;
      dpi << fx * iz, 0, -fx * Xc.x() * iz * iz, 0, fy * iz, -fy * Xc.y() * iz * iz;
      const Eigen::Matrix<double, 2, 3> Jw = dpi * cam.R;  // d residual / d X_world
      J->leftCols<3>() = -Jw * skew(xw_rot);               // left perturbation of R
      J->rightCols<3>() = Jw;
    }
    return r;
  };
  auto rms_of = [&](const Eigen::Matrix3d& Rm, const Eigen::Vector3d& tm) {
    double s = 0.0;
    for (const auto& o : obs) s += residual(o, Rm, tm, nullptr).squaredNorm();
    return obs.empty() ? 0.0 : std::sqrt(s / static_cast<double>(obs.size()));
  };

  if (config_.refine) {
    // The thesis solution's translation is the sphere centre; the rigid fit's is usually closer.
    t = best.t;
    const double delta = config_.huber_px;
    auto cost = [&](const Eigen::Matrix3d& Rm, const Eigen::Vector3d& tm) {
      double c = 0.0;
      for (const auto& o : obs) {
        const double e = residual(o, Rm, tm, nullptr).norm();
        c += e <= delta ? e * e : 2.0 * delta * e - delta * delta;  // Huber
      }
      return c;
    };
    auto solve = [&]() {
      double lambda = 1e-3;
      double c0 = cost(R, t);
      for (int it = 0; it < config_.max_iterations; ++it) {
        Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
        for (const auto& o : obs) {
          Eigen::Matrix<double, 2, 6> J;
          const Eigen::Vector2d r = residual(o, R, t, &J);
          const double e = r.norm();
          const double w = e <= delta ? 1.0 : delta / e;  // IRLS weight of the Huber loss
          H.noalias() += w * J.transpose() * J;
          g.noalias() += w * J.transpose() * r;
        }
        bool improved = false;
        for (int tries = 0; tries < 6 && !improved; ++tries) {
          Eigen::Matrix<double, 6, 6> A = H;
          A.diagonal() += lambda * H.diagonal() + Eigen::Matrix<double, 6, 1>::Constant(1e-12);
          const Eigen::Matrix<double, 6, 1> step = A.ldlt().solve(-g);
          if (!step.allFinite()) return;
          const Eigen::Matrix3d R2 = exp_so3(step.head<3>()) * R;
          const Eigen::Vector3d t2 = t + step.tail<3>();
          const double c2 = cost(R2, t2);
          if (c2 < c0) {
            R = R2;
            t = t2;
            improved = true;
            const bool small = step.head<3>().norm() < 1e-9 && step.tail<3>().norm() < 1e-6;
            c0 = c2;
            lambda = std::max(lambda / 4.0, 1e-9);
            if (small) return;
          } else {
            lambda *= 8.0;
          }
        }
        if (!improved) return;
      }
    };
    solve();
    // Views far off after the robust solve are outliers (a blob merged with a neighbour's):
    // drop them and solve again.
    std::vector<Observation> kept_obs;
    for (const auto& o : obs)
      if (residual(o, R, t, nullptr).norm() <= config_.outlier_px) kept_obs.push_back(o);
    if (kept_obs.size() != obs.size()) {
      obs = std::move(kept_obs);
      solve();
    }
    // Re-orthonormalise against drift of the multiplicative updates.
    R = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  }
  // LEDs still observed, and possible at the final pose.
  std::vector<bool> seen(pts_id.size(), false);
  for (const auto& o : obs) seen[o.point] = true;
  int used = 0;
  for (size_t k = 0; k < pts_id.size(); ++k) {
    if (!seen[k]) continue;
    if (!possible(R, t, pts_id[k], leds_id[k])) {
      return lost("LED " + std::to_string(marker_.leds[leds_id[k]].id) +
                  " identified but faces away from a camera that saw it");
    }
    ++used;
  }
  if (used < min_leds) {
    return lost("only " + std::to_string(used) + " LEDs left after outlier removal");
  }
  const double rms = rms_of(R, t);
  if (config_.refine && !(rms <= config_.max_rms_px)) {
    return lost("reprojection residual " + std::to_string(rms) + " px above max_rms_px");
  }
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  out.position_mm = t;
  out.orientation = q;
  out.status = PoseStatus::ok;
  out.leds_used = used;
  out.rms_px = rms;
  return out;
}

}  // namespace mimic::pose
