// What the benchmarks share: the source tree, the demonstrator cell they measure on, and timing
// by iteration for medians against a baseline of the same run.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <functional>
#include <map>
#include <mimic/marker_model.hpp>
#include <mimic/rig_calibration.hpp>
#include <string>
#include <utility>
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

// Every run's time, by benchmark family and size argument ("BM_X/1500" -> sized["BM_X"][1500]);
// runs without a number after the family (BM_X, BM_X/rgb) under their whole name in `single`.
struct RunTimes {
  std::map<std::string, std::map<std::size_t, double>> sized;
  std::map<std::string, double> single;
};

// The console output, then a table of ratios that `table` prints from the collected times
// (against a baseline of the same run). Times in each benchmark's unit; CPU time where the
// machine is shared with other work, wall time otherwise.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  enum class Clock { wall, cpu };
  RatioReporter(Clock clock, std::function<void(const RunTimes&)> table)
      : clock_(clock), table_(std::move(table)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      const double t = clock_ == Clock::cpu ? r.GetAdjustedCPUTime() : r.GetAdjustedRealTime();
      const std::string name = r.benchmark_name();
      const auto slash = name.find('/');
      if (slash + 1 < name.size() && std::isdigit(static_cast<unsigned char>(name[slash + 1])))
        times_.sized[name.substr(0, slash)][std::stoul(name.substr(slash + 1))] = t;
      else
        times_.single[name] = t;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    table_(times_);
  }

 private:
  Clock clock_;
  std::function<void(const RunTimes&)> table_;
  RunTimes times_;
};

}  // namespace mimic::bench
