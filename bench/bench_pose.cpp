// Match + pose per stereo frame (goal <= 0.1 ms; thesis §5.2.5: 6 ms for the whole chain).
// Baselines in the same run: one algebraic sphere fit of 10 points (the unit of the sphere search)
// and the thesis method (refine off); the ratios are printed as counters.
//
//   build/bench/bench_pose --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#ifdef MIMIC_HAVE_CERES
#include <ceres/ceres.h>
#include <ceres/rotation.h>
#endif

#include <cstdlib>
#include <mimic/marker_pose/pose_estimator.hpp>
#include <mimic/marker_pose/refinement.hpp>
#include <mimic/marker_pose/synthetic_blobs.hpp>
#include <random>
#include <string>

#include "bench_support.hpp"
#include "mimic/epipolar_matcher/epipolar_matching.hpp"
#include "mimic/geometry/sphere_fit.hpp"

namespace {

struct Fixture {
  mimic::RigCalibration rig = mimic::bench::demonstrator_rig();
  mimic::MarkerModel marker = mimic::bench::demonstrator_marker();
  std::vector<mimic::BlobSet> frames;
  Fixture() {
    std::mt19937 rng(7);
    mimic::marker_pose::SyntheticBlobOptions opt;
    opt.noise_px = 0.15;
    opt.crosstalk = 0.045;
    opt.yellow = marker.colour_index("yellow");
    opt.red = marker.colour_index("red");
    std::normal_distribution<double> g(0, 1);
    std::uniform_real_distribution<double> x(750, 1650), y(-450, 450), z(50, 350);
    for (int i = 0; i < 64; ++i) {
      const Eigen::Quaterniond q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
      frames.push_back(
          mimic::marker_pose::synthetic_blobs(rig, marker, q, {x(rng), y(rng), z(rng)}, opt, rng));
    }
  }
  mimic::epipolar::MatcherConfig mcfg() const {
    mimic::epipolar::MatcherConfig c;
    c.confusable = {{marker.colour_index("yellow"), marker.colour_index("red")}};
    return c;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_SphereFit10(benchmark::State& state) {
  std::vector<Eigen::Vector3d> pts;
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < 10; ++i)
    pts.push_back(Eigen::Vector3d(1200, 0, 200) +
                  50 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  for (auto _ : state) benchmark::DoNotOptimize(mimic::fit_sphere_algebraic(pts));
}
BENCHMARK(BM_SphereFit10);

void match_pose(benchmark::State& state, const char* method, bool refine) {
  auto& f = fixture();
  const mimic::epipolar::Matcher matcher(f.rig.cameras, f.mcfg());
  mimic::marker_pose::PoseConfig pc;
  pc.method = method;
  pc.refine = refine;
  pc.track = false;  // unrelated random poses: every frame is identified from scratch
  mimic::marker_pose::PoseEstimator est(f.marker, f.rig.cameras, pc);
  size_t i = 0, ok = 0, n = 0;
  for (auto _ : state) {
    const auto c = matcher.match(f.frames[i++ % f.frames.size()]);
    const auto p = est.estimate(c);
    ok += p.status == mimic::PoseStatus::ok;
    ++n;
    benchmark::DoNotOptimize(p);
  }
  state.counters["ok_fraction"] = static_cast<double>(ok) / n;
}
void BM_MatchPose_Thesis(benchmark::State& s) { match_pose(s, "thesis", false); }
void BM_MatchPose_ThesisRefine(benchmark::State& s) { match_pose(s, "thesis", true); }
void BM_MatchPose_Model(benchmark::State& s) { match_pose(s, "model", true); }
BENCHMARK(BM_MatchPose_Thesis)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MatchPose_ThesisRefine)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MatchPose_Model)->Unit(benchmark::kMicrosecond);

// The refinement alone: the analytic Levenberg-Marquardt of refinement.hpp against Ceres
// (automatic derivatives, angle-axis + translation, Huber loss, dense QR) on the same
// observations of a 10-LED stereo view, from the same perturbed start. Both reach the truth; the
// ratio is why marker_pose keeps its small solver inside a 0.2 ms online budget.
struct RefineProblem {
  std::vector<mimic::marker_pose::PinholeCamera> cams;
  std::vector<mimic::marker_pose::ReprojectionObservation> obs;
  mimic::marker_pose::RigidPose truth, start;
};

const RefineProblem& refine_problem() {
  static RefineProblem p = [] {
    RefineProblem p;
    auto& f = fixture();
    p.cams = mimic::marker_pose::pinhole_cameras(f.rig.cameras);
    p.truth = {Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, -2, 1).normalized()))
                   .toRotationMatrix(),
               Eigen::Vector3d(1150, 40, 210)};
    for (int c = 0; c < static_cast<int>(p.cams.size()); ++c)
      for (size_t l = 0; l < f.marker.leds.size(); ++l) {
        const Eigen::Vector3d x = p.truth.R * f.marker.leds[l].position_mm + p.truth.t;
        const Eigen::Vector3d n = p.truth.R * f.marker.normal(l);
        if (n.dot((p.cams[c].centre_world_mm - x).normalized()) < 0.2) continue;
        Eigen::Vector2d xy;
        if (p.cams[c].focal_project(x, &xy))
          p.obs.push_back({f.marker.leds[l].position_mm, c, xy, static_cast<int>(l)});
      }
    p.start = {mimic::marker_pose::exp_so3(Eigen::Vector3d(0.01, -0.02, 0.015)) * p.truth.R,
               p.truth.t + Eigen::Vector3d(2, -1, 3)};
    return p;
  }();
  return p;
}

void BM_Refine_Analytic(benchmark::State& state) {
  const auto& p = refine_problem();
  const mimic::marker_pose::ReprojectionCost cost(p.cams, 1.0);
  double err = 0;
  for (auto _ : state) {
    auto pose = p.start;
    const auto rep = mimic::marker_pose::solve_pose_lm(cost, p.obs, &pose, {});
    err = (pose.t - p.truth.t).norm();
    state.counters["iterations"] = rep.iterations;

    benchmark::DoNotOptimize(pose);
  }
  state.counters["views"] = static_cast<double>(p.obs.size());
  state.counters["error_mm"] = err;
}
BENCHMARK(BM_Refine_Analytic)->Unit(benchmark::kMicrosecond);

#ifdef MIMIC_HAVE_CERES
struct CeresReprojection {
  Eigen::Vector3d x;
  const mimic::marker_pose::PinholeCamera* cam;
  Eigen::Vector2d xy;
  template <typename T>
  bool operator()(const T* aa, const T* t, T* r) const {
    const T p[3] = {T(x.x()), T(x.y()), T(x.z())};
    T q[3];
    ceres::AngleAxisRotatePoint(aa, p, q);
    for (int i = 0; i < 3; ++i) q[i] += t[i];
    T X[3];
    for (int i = 0; i < 3; ++i)
      X[i] =
          T(cam->R(i, 0)) * q[0] + T(cam->R(i, 1)) * q[1] + T(cam->R(i, 2)) * q[2] + T(cam->t(i));
    r[0] = T(cam->fx) * X[0] / X[2] - T(xy.x());
    r[1] = T(cam->fy) * X[1] / X[2] - T(xy.y());
    return true;
  }
};

void BM_Refine_Ceres(benchmark::State& state) {
  const auto& p = refine_problem();
  double err = 0;
  for (auto _ : state) {
    double aa[3], t[3] = {p.start.t.x(), p.start.t.y(), p.start.t.z()};
    const Eigen::AngleAxisd a(p.start.R);
    const Eigen::Vector3d v = a.axis() * a.angle();
    aa[0] = v.x(), aa[1] = v.y(), aa[2] = v.z();
    ceres::Problem problem;
    for (const auto& o : p.obs)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<CeresReprojection, 2, 3, 3>(
              new CeresReprojection{o.x_marker_mm, &p.cams[o.camera], o.focal_xy}),
          new ceres::HuberLoss(1.0), aa, t);
    ceres::Solver::Options opt;
    opt.linear_solver_type = ceres::DENSE_QR;
    opt.max_num_iterations = 15;
    opt.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(opt, &problem, &summary);
    err = (Eigen::Vector3d(t[0], t[1], t[2]) - p.truth.t).norm();
    benchmark::DoNotOptimize(t);
  }
  state.counters["error_mm"] = err;
}
BENCHMARK(BM_Refine_Ceres)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace

BENCHMARK_MAIN();
