// Calibration time of a grid capture: 605 nodes (11 x 11 x 5 at 100 mm, the default grid of
// thesis §5.2.1's workspace) x 2 distorted cameras, detections with 0.1 px noise. Measured: the
// normalised DLT of both cameras, the joint bundle adjustment alone, and the whole solve of the
// calibrate-grid pipeline (thesis DLT, normalised DLT, adjustment, hold-out evaluation). Baseline
// in the same run: OpenCV's calibrateCamera on both cameras from the same DLT seed; each
// benchmark's `vs_opencv` counter is its CPU time over the baseline's.
//
//   build/bin/bench_calibration --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <ctime>
#include <mimic/grid_calibration/bundle_adjustment.hpp>
#include <mimic/grid_calibration/calibrate.hpp>
#include <mimic/grid_calibration/dlt.hpp>
#include <mimic/grid_calibration/opencv_peer.hpp>
#include <opencv2/core/utility.hpp>
#include <random>

namespace gc = mimic::grid_calibration;

namespace {

mimic::CameraModel camera(const Eigen::Vector3d& centre, double f, const Eigen::Vector2d& c,
                          const std::array<double, 5>& dist) {
  mimic::CameraModel m;
  m.width = 960;
  m.height = 720;
  m.K << f, 0, c(0), 0, f, c(1), 0, 0, 1;
  for (int i = 0; i < 5; ++i) m.dist(i) = dist[i];
  const Eigen::Vector3d z = (Eigen::Vector3d(0, 0, 200) - centre).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d(0, 0, -1).cross(z).normalized();
  m.R.row(0) = x;
  m.R.row(1) = z.cross(x);
  m.R.row(2) = z;
  m.t = -m.R * centre;
  return m;
}

struct Capture {
  gc::GridCapture grid;
  std::vector<Eigen::Vector3d> nodes;
  std::vector<mimic::CameraModel> start;  // normalised DLT per camera
  std::vector<std::vector<Eigen::Vector3d>> world;
  std::vector<std::vector<Eigen::Vector2d>> pixels;
};

const Capture& capture() {
  static const Capture cap = [] {
    Capture c;
    const std::vector<mimic::CameraModel> truth = {
        camera({300, -1500, 1000}, 1000, {489, 352}, {-0.28, 0.11, 0.0012, -0.0009, -0.018}),
        camera({-1250, -1000, 900}, 1050, {474, 369}, {-0.21, 0.07, -0.0007, 0.0011, 0.0})};
    const auto grid = mimic::grid_nodes({-500, -500, 0}, {500, 500, 400}, 100.0);
    c.grid.grid_file = "grid.csv";
    c.grid.nodes = grid;
    c.grid.camera_count = 2;
    c.grid.image_width = 960;
    c.grid.image_height = 720;
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 0.1);
    c.world.resize(2);
    c.pixels.resize(2);
    for (const auto& n : grid) c.nodes.push_back(n.position_mm);
    for (int k = 0; k < 2; ++k)
      for (size_t i = 0; i < grid.size(); ++i) {
        const auto p = mimic::project(truth[k], grid[i].position_mm);
        if (!p || (*p)(0) < 2 || (*p)(1) < 2 || (*p)(0) > 957 || (*p)(1) > 717) continue;
        const Eigen::Vector2d px = *p + Eigen::Vector2d(noise(rng), noise(rng));
        c.grid.observations.push_back({k, static_cast<int>(i), px});
        c.world[k].push_back(grid[i].position_mm);
        c.pixels[k].push_back(px);
      }
    for (int k = 0; k < 2; ++k) {
      auto cam = gc::camera_from_decomposition(
          gc::decompose_projection(gc::estimate_dlt(c.world[k], c.pixels[k]).P), 960, 720);
      cam.K(0, 1) = 0;
      c.start.push_back(cam);
    }
    return c;
  }();
  return cap;
}

// CPU time of the process: ratios stay meaningful on a shared, loaded machine. Both solvers run
// on one thread (Ceres: num_threads 1; OpenCV: setNumThreads(1) in main).
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void opencv_both() {
  const Capture& c = capture();
  for (int k = 0; k < 2; ++k) {
    const auto r = gc::calibrate_camera_opencv(c.start[k], c.world[k], c.pixels[k]);
    benchmark::DoNotOptimize(r.camera.K(0, 0));
  }
}

// The ratio against the baseline from alternating calls (f, baseline, f, baseline, ...) after the
// timed loop, so that a change of machine load affects both alike.
template <typename F>
void timed(benchmark::State& state, F&& f) {
  for (auto _ : state) f();
  double mine = 0.0, base = 0.0;
  for (int i = 0; i < 8; ++i) {
    double t = cpu_seconds();
    f();
    mine += cpu_seconds() - t;
    t = cpu_seconds();
    opencv_both();
    base += cpu_seconds() - t;
  }
  state.counters["vs_opencv"] = mine / base;
  state.counters["observations"] = static_cast<double>(capture().grid.observations.size());
}

void BM_OpenCvCalibrateCamera_Baseline(benchmark::State& state) { timed(state, opencv_both); }
BENCHMARK(BM_OpenCvCalibrateCamera_Baseline)->Unit(benchmark::kMillisecond);

void BM_NormalisedDlt(benchmark::State& state) {
  const Capture& c = capture();
  timed(state, [&] {
    for (int k = 0; k < 2; ++k) {
      const auto d = gc::decompose_projection(gc::estimate_dlt(c.world[k], c.pixels[k]).P);
      benchmark::DoNotOptimize(d.K(0, 0));
    }
  });
}
BENCHMARK(BM_NormalisedDlt)->Unit(benchmark::kMillisecond);

void BM_BundleAdjustment(benchmark::State& state) {
  const Capture& c = capture();
  int iterations = 0;
  timed(state, [&] {
    const auto r = gc::bundle_adjust(c.start, c.nodes, c.grid.observations, {});
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.cameras[0].K(0, 0));
  });
  state.counters["solver_iterations"] = iterations;
}
BENCHMARK(BM_BundleAdjustment)->Unit(benchmark::kMillisecond);

void BM_BundleAdjustment_NodesFixed(benchmark::State& state) {
  const Capture& c = capture();
  gc::BundleOptions o;
  o.node_sigma_mm = 0.0;
  timed(state, [&] {
    const auto r = gc::bundle_adjust(c.start, c.nodes, c.grid.observations, o);
    benchmark::DoNotOptimize(r.cameras[0].K(0, 0));
  });
}
BENCHMARK(BM_BundleAdjustment_NodesFixed)->Unit(benchmark::kMillisecond);

void BM_WholeCalibration(benchmark::State& state) {
  gc::CalibrationOptions o;
  o.compare_opencv = false;
  timed(state, [&] {
    const auto g = gc::calibrate_grid(capture().grid, o);
    benchmark::DoNotOptimize(g.result.rig.cameras[0].K(0, 0));
  });
}
BENCHMARK(BM_WholeCalibration)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
