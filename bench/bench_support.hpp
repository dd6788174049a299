// What the benchmarks share: the source tree, the demonstrator cell they measure on, and timing
// by iteration for medians against a baseline of the same run.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <map>
#include <mimic/marker_model.hpp>
#include <mimic/rig_calibration.hpp>
#include <string>
#include <vector>

namespace mimic::bench {

// The source tree the build was configured from; $MIMIC_SOURCE_DIR points a moved build elsewhere.
inline std::string source_dir() {
  if (const char* s = std::getenv("MIMIC_SOURCE_DIR")) return s;
  return MIMIC_SOURCE_DIR;
}

// The thesis' demonstrator cell (§5.1): two cameras, the 20-LED dodecahedron marker.
inline RigCalibration demonstrator_rig() {
  return read_rig_calibration(source_dir() + "/pipelines/rigs/demonstrator.yaml");
}
inline MarkerModel demonstrator_marker() {
  return read_marker_model(source_dir() + "/pipelines/markers/dodecahedron20.yaml");
}

// Wall time (ms) of every iteration of the named measurements, for medians that a benchmark
// prints against its baseline of the same run.
inline std::map<std::string, std::vector<double>>& timings_ms() {
  static std::map<std::string, std::vector<double>> ms;
  return ms;
}

template <typename F>
void timed(benchmark::State& state, const std::string& name, F&& f) {
  auto& v = timings_ms()[name];
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    v.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace mimic::bench
