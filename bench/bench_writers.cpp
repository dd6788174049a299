// The five robot-language writers on a free-hand plan of 1500 and 15000 moves (one per tracked
// point, as the segmenter makes them): time per line of text, and each writer against a plain
// copy of the plan measured in the same run (the baseline).
//   build/bin/bench_writers
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "bench_support.hpp"
#include "mimic/abb_rapid/abb_rapid.hpp"
#include "mimic/fanuc_ls/fanuc_ls.hpp"
#include "mimic/kuka_krl/kuka_krl.hpp"
#include "mimic/motoman_inform/motoman_inform.hpp"
#include "mimic/program_text.hpp"
#include "mimic/urscript/urscript.hpp"

namespace {

using namespace mimic;

// Spray passes of 300 moves, speeds and blends varying, the spray switched per pass.
MotionPlan plan_of(size_t moves) {
  MotionPlan plan;
  plan.name = "bench";
  plan.pl_mm = {0, 5, 10, 25, 50, 100, 200, 400, 800};
  for (size_t k = 0; k < moves; ++k) {
    const size_t pass = k / 300, i = k % 300;
    if (i == 0 && k > 0) {
      PlanStep on;
      on.kind = PlanStep::Kind::set_output;
      on.set_output.output = 1;
      on.set_output.on = pass % 2 == 1;
      plan.steps.push_back(on);
    }
    PlanStep s;
    const double u = double(i) / 299.0;
    s.move.position_mm = {800 + 800 * (pass % 2 ? 1 - u : u), -400 + 2.0 * double(pass % 400),
                          150 + 60 * std::sin(7 * u)};
    s.move.orientation =
        Eigen::AngleAxisd(0.3 * std::sin(0.01 * double(k)), Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
    s.move.speed_mm_s = 100 + 300 * (0.5 + 0.5 * std::sin(0.05 * double(k)));
    s.move.blend_mm = i == 299 ? 0 : 5;
    plan.steps.push_back(s);
  }
  return plan;
}

const MotionPlan& plan(size_t n) {
  static std::map<size_t, MotionPlan> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, plan_of(n)).first;
  return it->second;
}

size_t lines_of(const RobotProgram& p) {
  size_t n = 0;
  for (const auto& f : p.files) n += count_lines(f.content);
  return n;
}

template <typename Write>
void run_writer(benchmark::State& st, Write write) {
  const MotionPlan& p = plan(size_t(st.range(0)));
  size_t lines = 0;
  for (auto _ : st) {
    RobotProgram prog = write(p);
    lines = lines_of(prog);
    benchmark::DoNotOptimize(prog.files.data());
  }
  st.counters["lines"] = double(lines);
  st.counters["ns_per_line"] =
      benchmark::Counter(double(lines) * double(st.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Baseline_CopyPlan(benchmark::State& st) {  // touching every step once
  const MotionPlan& p = plan(size_t(st.range(0)));
  for (auto _ : st) {
    MotionPlan c = p;
    benchmark::DoNotOptimize(c.steps.data());
  }
}
void BM_Motoman(benchmark::State& st) {
  motoman::Options o;
  o.date = "2026/01/01 00:00";
  run_writer(st, [&](const MotionPlan& p) { return motoman::write(p, o); });
}
void BM_Abb(benchmark::State& st) {
  run_writer(st, [](const MotionPlan& p) { return abb::write(p, {}); });
}
void BM_Kuka(benchmark::State& st) {
  run_writer(st, [](const MotionPlan& p) { return kuka::write(p, {}); });
}
void BM_Fanuc(benchmark::State& st) {
  fanuc::Options o;
  o.date = "26-01-01";
  run_writer(st, [&](const MotionPlan& p) { return fanuc::write(p, o); });
}
void BM_Ur(benchmark::State& st) {
  run_writer(st, [](const MotionPlan& p) { return ur::write(p, {}); });
}
// One number as the writers format it, against snprintf's "%.3f" (the old way).
void BM_FormatFixed(benchmark::State& st) {
  double v = 1234.5678;
  for (auto _ : st) {
    benchmark::DoNotOptimize(format_fixed(v, 3));
    v += 0.001;
  }
}
void BM_Snprintf(benchmark::State& st) {
  double v = 1234.5678;
  for (auto _ : st) {
    char buf[32];
    benchmark::DoNotOptimize(std::snprintf(buf, sizeof buf, "%.3f", v));
    benchmark::DoNotOptimize(std::string(buf));
    v += 0.001;
  }
}

#define SIZES ->Arg(1500)->Arg(15000)->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_Baseline_CopyPlan) SIZES;
BENCHMARK(BM_Motoman) SIZES;
BENCHMARK(BM_Abb) SIZES;
BENCHMARK(BM_Kuka) SIZES;
BENCHMARK(BM_Fanuc) SIZES;
BENCHMARK(BM_Ur) SIZES;
BENCHMARK(BM_FormatFixed);
BENCHMARK(BM_Snprintf);

// Prints each writer's time against the copy of the plan, the growth from 1.5k to 15k, and the
// formatter against snprintf.
void print_ratios(const bench::RunTimes& rt) {
  std::printf("\n== Writers against a copy of the plan (same run) ==\n");
  const auto base = rt.sized.find("BM_Baseline_CopyPlan");
  for (const auto& [name, t] : rt.sized) {
    if (!t.count(1500) || base == rt.sized.end() || !base->second.count(1500)) continue;
    std::printf("  %-22s 1500: %9.1f us  x copy: %7.1f", name.c_str(), t.at(1500),
                t.at(1500) / base->second.at(1500));
    if (t.count(15000)) std::printf("  15k/1.5k growth: %5.2f", t.at(15000) / t.at(1500) / 10);
    std::printf("\n");
  }
  if (rt.single.count("BM_FormatFixed") && rt.single.count("BM_Snprintf"))
    std::printf("  format_fixed against snprintf(\"%%.3f\") + string: %.2f\n",
                rt.single.at("BM_FormatFixed") / rt.single.at("BM_Snprintf"));
}

}  // namespace

int main(int argc, char** argv) {
  // The steady state of a heap that is reused (as bench_offline_chain): without this, glibc maps
  // each text over its mmap threshold afresh and the first touch of every page (~10 us on this
  // VM) decides the times, depending on what the writer measured before left behind. CPU time:
  // the machine is shared.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  benchmark::Initialize(&argc, argv);
  bench::RatioReporter reporter(bench::RatioReporter::Clock::cpu, print_ratios);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
