// Match + pose per stereo frame (goal <= 0.1 ms; thesis §5.2.5: 6 ms for the whole chain).
// Baselines in the same run: one algebraic sphere fit of 10 points (the unit of the sphere search)
// and the thesis method (refine off); the ratios are printed as counters.
//
//   build/bench/bench_pose --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>
#include <string>

#include "matchers/epipolar_matcher/epipolar_matching.hpp"
#include "mimic/geometry/sphere_fit.hpp"
#include <mimic/marker_pose/pose_estimator.hpp>
#include <mimic/marker_pose/synthetic_blobs.hpp>

namespace {

// The source tree: bench/CMakeLists.txt passes no folder, so it is derived from this file's path
// (absolute under CMake + Ninja), or taken from $MIMIC_SOURCE_DIR.
const std::string kSource = [] {
  if (const char* env = std::getenv("MIMIC_SOURCE_DIR")) return std::string(env);
  std::string f = __FILE__;
  return f.substr(0, f.rfind("/bench/"));
}();

struct Fixture {
  mimic::RigCalibration rig =
      mimic::read_rig_calibration(kSource + "/pipelines/rigs/demonstrator.yaml");
  mimic::MarkerModel marker =
      mimic::read_marker_model(kSource + "/pipelines/markers/dodecahedron20.yaml");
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

}  // namespace

BENCHMARK_MAIN();
