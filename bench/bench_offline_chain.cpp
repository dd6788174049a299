// The offline chain (gap fill, both smoothers, segmentation, code generation, writing; thesis
// §4.4) on 1500, 15,000 and 150,000 poses, plus its figures on the synthetic spray path (Table 5.7,
// smoother errors against the true path, timing fidelity per segment).
//
//   build-X/bin/bench_offline_chain                 figures, then the benchmarks and the ratios
//   build-X/bin/bench_offline_chain --figures-only
//   build-X/bin/bench_offline_chain --write-demo DIR   writes DIR/spray_poses.csv + spray_io.csv
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <numbers>

#include "bench_support.hpp"
#include "mimic/abb_rapid/abb_rapid.hpp"
#include "mimic/fanuc_ls/fanuc_ls.hpp"
#include "mimic/gap_filler/gap_fill.hpp"
#include "mimic/gap_filler/glitches.hpp"
#include "mimic/geometry/quaternion_interp.hpp"
#include "mimic/kuka_krl/kuka_krl.hpp"
#include "mimic/motoman_inform/motoman_inform.hpp"
#include "mimic/robot_cell.hpp"
#include "mimic/segmenter/segment.hpp"
#include "mimic/smoother/smooth.hpp"
#include "mimic/synthetic_spray_path/spray_path.hpp"
#include "mimic/trajectory_accumulator/assemble.hpp"
#include "mimic/trajectory_io.hpp"
#include "mimic/urscript/urscript.hpp"

using namespace mimic;
using namespace mimic::trajectory;
using namespace mimic::synthetic;

namespace {

struct Demo {
  SprayScenario scenario;
  std::vector<MarkerPose> poses;
  std::vector<IoEvent> io;
};

const Demo& demo(size_t n) {
  static std::map<size_t, std::unique_ptr<Demo>> cache;
  auto& d = cache[n];
  if (!d) {
    d = std::make_unique<Demo>();
    d->scenario = n == 0 ? SprayScenario{} : spray_scenario_with(n);
    d->poses = spray_poses(d->scenario);
    d->io = spray_io(d->scenario);
  }
  return *d;
}

Trajectory filled(const Demo& d) {
  std::vector<std::string> w;
  return fill_gaps(assemble_trajectory(d.poses, d.io, w), {}, w);
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

SmoothOptions thesis_options(int oversample) {
  SmoothOptions o;
  o.method = SmoothMethod::thesis;
  o.orientation = OrientationSmoothing::squad;
  o.oversample = oversample;
  return o;
}
SmoothOptions default_options(int oversample) {
  SmoothOptions o;
  o.oversample = oversample;
  return o;
}

double chord_length(const Trajectory& t, size_t* points) {
  double l = 0;
  *points = 0;
  for (const auto& p : t.pieces) {
    for (size_t i = 1; i < p.size(); ++i) l += (p[i].position_mm - p[i - 1].position_mm).norm();
    *points += p.size();
  }
  return l;
}

void table_5_7() {
  const Demo& d = demo(0);
  const Trajectory f = filled(d);
  size_t n = 0;
  const double raw_len = chord_length(f, &n);
  double true_len = 0;
  {
    Eigen::Vector3d prev = spray_truth(d.scenario, 0).position_mm;
    for (double t = 1e-3; t <= spray_duration_s(d.scenario); t += 1e-3) {
      const Eigen::Vector3d p = spray_truth(d.scenario, t).position_mm;
      true_len += (p - prev).norm();
      prev = p;
    }
  }
  std::printf(
      "\n== Table 5.7 on the synthetic spray path (%zu poses at %.0f Hz, %.1f s; true path "
      "length %.0f mm) ==\n",
      d.poses.size(), d.scenario.rate_hz, spray_duration_s(d.scenario), true_len);
  std::printf("%-26s %8s %16s %14s %14s\n", "sampling rate", "points", "chord length mm",
              "spacing mm", "time ms");
  std::printf("%-26s %8zu %16.0f %14.2f %14.3f\n", "piecewise linear @ Ft", n, raw_len,
              raw_len / double(n - f.pieces.size()), 0.0);
  for (const char* method : {"thesis", "time_spline"})
    for (int k : {1, 2, 4, 8, 16, 32}) {
      const SmoothOptions o =
          std::strcmp(method, "thesis") == 0 ? thesis_options(k) : default_options(k);
      double best = 1e300;
      Trajectory s;
      for (int rep = 0; rep < 5; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        s = smooth_trajectory(f, o);
        best = std::min(best, ms_since(t0));
      }
      size_t m = 0;
      const double len = chord_length(s, &m);
      char name[64];
      std::snprintf(name, sizeof name, "%s %dx Ft", method, k);
      std::printf("%-26s %8zu %16.0f %14.2f %14.3f\n", name, m, len,
                  len / double(m - s.pieces.size()), best);
    }
  std::printf(
      "(time: position and orientation smoothing and resampling of the whole path, best of "
      "5; the thesis measured B-spline evaluation only)\n");
}

struct Errors {
  double rms_t = 0, max_t = 0, rms_g = 0, max_g = 0, rms_o = 0, max_o = 0;
  size_t n = 0;
};

Errors errors(const SprayScenario& sc, const Trajectory& tr) {
  Errors e;
  for (const auto& pc : tr.pieces)
    for (const auto& s : pc) {
      const TruePose tp = spray_truth(sc, s.t_s);
      const double dt = (s.position_mm - tp.position_mm).norm();
      const double dg = distance_to_truth(sc, s.position_mm, s.t_s, 0.5);
      const double dq =
          rotation_angle_between(s.orientation, tp.orientation) * 180 / std::numbers::pi;
      e.rms_t += dt * dt, e.rms_g += dg * dg, e.rms_o += dq * dq;
      e.max_t = std::max(e.max_t, dt), e.max_g = std::max(e.max_g, dg),
      e.max_o = std::max(e.max_o, dq);
      ++e.n;
    }
  e.rms_t = std::sqrt(e.rms_t / double(e.n));
  e.rms_g = std::sqrt(e.rms_g / double(e.n));
  e.rms_o = std::sqrt(e.rms_o / double(e.n));
  return e;
}

void error_table() {
  const Demo& d = demo(0);
  const Trajectory f = filled(d);
  std::vector<std::string> w;
  const Trajectory raw = assemble_trajectory(d.poses, d.io, w);
  std::printf(
      "\n== Errors against the true path (synthetic spray, noise sigma x,y %.1f z %.1f mm, "
      "%.1f deg; %zu of %zu poses lost) ==\n",
      d.scenario.noise_mm.x(), d.scenario.noise_mm.z(), d.scenario.noise_deg, raw.lost_poses,
      d.poses.size());
  std::printf("%-34s %7s | %-19s | %-19s | %-19s\n", "", "samples", "time-aligned mm",
              "geometric mm", "orientation deg");
  std::printf("%-34s %7s | %9s %9s | %9s %9s | %9s %9s\n", "path", "", "RMS", "max", "RMS", "max",
              "RMS", "max");
  auto row = [&](const char* name, const Trajectory& t) {
    const Errors e = errors(d.scenario, t);
    std::printf("%-34s %7zu | %9.3f %9.3f | %9.3f %9.3f | %9.3f %9.3f\n", name, e.n, e.rms_t,
                e.max_t, e.rms_g, e.max_g, e.rms_o, e.max_o);
  };
  row("raw tracked (no gaps filled)", raw);
  row("raw + gap fill", f);
  for (int dec : {1, 2, 3}) {
    SmoothOptions o = thesis_options(1);
    o.decimate = dec;
    char name[64];
    std::snprintf(name, sizeof name, "thesis s=%d k=1 (Squad w=0.5)", dec);
    row(name, smooth_trajectory(f, o));
  }
  row("thesis s=3 k=4 (default thesis)", smooth_trajectory(f, thesis_options(4)));
  {
    SmoothOptions o = default_options(1);
    o.orientation = OrientationSmoothing::squad;
    row("time_spline k=1, Squad orientation", smooth_trajectory(f, o));
  }
  row("time_spline k=1", smooth_trajectory(f, default_options(1)));
  row("time_spline k=4 (default)", smooth_trajectory(f, default_options(4)));
}

void timing_fidelity() {
  const Demo& d = demo(0);
  const Trajectory f = filled(d);
  struct Case {
    const char* name;
    SmoothOptions smooth;
    SegmentMode mode;
    SpeedSource speed;
  };
  const Case cases[] = {
      {"default: time_spline, free_hand", default_options(4), SegmentMode::free_hand,
       SpeedSource::timestamps},
      {"time_spline, lines", default_options(4), SegmentMode::lines, SpeedSource::timestamps},
      {"thesis smoother, free_hand", thesis_options(4), SegmentMode::free_hand,
       SpeedSource::timestamps},
      {"thesis smoother, carried speeds", thesis_options(4), SegmentMode::free_hand,
       SpeedSource::carried},
  };
  for (const auto& c : cases) {
    const Trajectory s = smooth_trajectory(f, c.smooth);
    SegmentOptions so;
    so.mode = c.mode;
    so.speed = c.speed;
    SegmentReport rep;
    const MotionPlan plan = segment_trajectory(s, demonstrator_robot_cell(), so, rep);
    std::printf("\n== Timing fidelity: %s (%zu moves, %zu stops, %zu segments) ==\n", c.name,
                rep.moves, rep.stops, plan.segments.size());
    double worst = 0, demo_total = 0, prog_total = 0;
    for (const auto& g : plan.segments) {
      const double r = g.demo_duration_s > 0 ? g.programmed_duration_s / g.demo_duration_s - 1 : 0;
      worst = std::max(worst, std::abs(r));
      demo_total += g.demo_duration_s;
      prog_total += g.programmed_duration_s;
      if (c.mode == SegmentMode::free_hand && c.speed == SpeedSource::timestamps &&
          c.smooth.method == SmoothMethod::time_spline)
        std::printf(
            "  %-6s %7.2f..%7.2f s  operator %7.3f s  robot %7.3f s  %+7.3f %%  %8.0f mm  %5d "
            "steps\n",
            g.kind == PlanSegment::Kind::stop ? "stop" : "motion", g.begin_s, g.end_s,
            g.demo_duration_s, g.programmed_duration_s, 100 * r, g.length_mm,
            g.end_step - g.first_step);
    }
    std::printf("  total operator %.3f s, robot %.3f s; worst segment %.3f %% (goal 5 %%)\n",
                demo_total, prog_total, 100 * worst);
  }
}

void backends() {
  const Demo& d = demo(0);
  const Trajectory s = smooth_trajectory(filled(d), default_options(4));
  SegmentReport rep;
  const MotionPlan plan = segment_trajectory(s, demonstrator_robot_cell(), SegmentOptions{}, rep);
  std::printf("\n== Programs for the demo (default chain: %zu moves) ==\n", rep.moves);
  auto show = [](const char* lang, const RobotProgram& p) {
    size_t lines = 0, bytes = 0;
    for (const auto& f : p.files) {
      bytes += f.content.size();
      for (char ch : f.content) lines += ch == '\n';
    }
    std::printf("  %-16s %3zu files %8zu lines %9zu bytes\n", lang, p.files.size(), lines, bytes);
  };
  try {
    motoman::Options o;
    o.date = "2026/01/01 00:00";
    show("motoman_inform", motoman::write(plan, o));
  } catch (const std::exception& e) {
    std::printf("  motoman_inform: %s\n", e.what());
  }
  try {
    show("abb_rapid", abb::write(plan, abb::Options{}));
  } catch (const std::exception& e) {
    std::printf("  abb_rapid: %s\n", e.what());
  }
  try {
    show("kuka_krl", kuka::write(plan, kuka::Options{}));
  } catch (const std::exception& e) {
    std::printf("  kuka_krl: %s\n", e.what());
  }
  try {
    show("fanuc_ls", fanuc::write(plan, fanuc::Options{}));
  } catch (const std::exception& e) {
    std::printf("  fanuc_ls: %s\n", e.what());
  }
  try {
    show("urscript", ur::write(plan, ur::Options{}));
  } catch (const std::exception& e) {
    std::printf("  urscript: %s\n", e.what());
  }
}

// --- benchmarks ---

size_t size_arg(const benchmark::State& st) { return size_t(st.range(0)); }

// Each benchmark calls its work once before timing, so that every size is measured with a warm
// heap (see main).
template <typename F>
void run(benchmark::State& st, F&& work) {
  work();
  for (auto _ : st) work();
}

void BM_Baseline_CopyPoses(benchmark::State& st) {  // the baseline: touching every pose once
  const Demo& d = demo(size_arg(st));
  run(st, [&] {
    std::vector<MarkerPose> c = d.poses;
    benchmark::DoNotOptimize(c.data());
  });
}
void BM_GlitchesAndGapFill(benchmark::State& st) {
  const Demo& d = demo(size_arg(st));
  std::vector<std::string> w;
  const Trajectory raw = assemble_trajectory(d.poses, d.io, w);
  run(st, [&] {
    GlitchReport g;
    benchmark::DoNotOptimize(fill_gaps(reject_glitches(raw, GapFillOptions{}, g), {}, w));
  });
}
void BM_SmoothThesis(benchmark::State& st) {
  const Trajectory f = filled(demo(size_arg(st)));
  run(st, [&] { benchmark::DoNotOptimize(smooth_trajectory(f, thesis_options(4))); });
}
void BM_SmoothTimeSpline(benchmark::State& st) {
  const Trajectory f = filled(demo(size_arg(st)));
  run(st, [&] { benchmark::DoNotOptimize(smooth_trajectory(f, default_options(4))); });
}
void BM_Segment(benchmark::State& st) {
  const Trajectory s = smooth_trajectory(filled(demo(size_arg(st))), default_options(4));
  const RobotCell robot = demonstrator_robot_cell();
  run(st, [&] {
    SegmentReport rep;
    benchmark::DoNotOptimize(segment_trajectory(s, robot, SegmentOptions{}, rep));
  });
}
void BM_WriteMotoman(benchmark::State& st) {
  const Trajectory s = smooth_trajectory(filled(demo(size_arg(st))), default_options(4));
  SegmentReport rep;
  const MotionPlan plan = segment_trajectory(s, demonstrator_robot_cell(), SegmentOptions{}, rep);
  motoman::Options o;
  o.date = "2026/01/01 00:00";
  run(st, [&] { benchmark::DoNotOptimize(motoman::write(plan, o)); });
}
// The filtered trajectory's CSV text (format_trajectory_csv), as the chain writes it.
void BM_FormatTrajectoryCsv(benchmark::State& st) {
  const Trajectory s = smooth_trajectory(filled(demo(size_arg(st))), default_options(4));
  run(st, [&] { benchmark::DoNotOptimize(format_trajectory_csv(s)); });
}
// The default chain up to the motion plan: assemble, glitch rejection and gap fill, smooth
// (time_spline, 4x), segment.
MotionPlan plan_chain(const Demo& d, const RobotCell& robot, Trajectory& smoothed) {
  std::vector<std::string> w;
  GlitchReport g;
  const Trajectory f =
      fill_gaps(reject_glitches(assemble_trajectory(d.poses, d.io, w), GapFillOptions{}, g), {}, w);
  smoothed = smooth_trajectory(f, default_options(4));
  SegmentReport rep;
  return segment_trajectory(smoothed, robot, SegmentOptions{}, rep);
}
void BM_ChainToPlan(benchmark::State& st) {
  const Demo& d = demo(size_arg(st));
  const RobotCell robot = demonstrator_robot_cell();
  run(st, [&] {
    Trajectory s;
    benchmark::DoNotOptimize(plan_chain(d, robot, s));
  });
}
// The whole default chain: the plan, then MOTOMAN jobs and the filtered CSV text.
void BM_Chain(benchmark::State& st) {
  const Demo& d = demo(size_arg(st));
  const RobotCell robot = demonstrator_robot_cell();
  motoman::Options o;
  o.date = "2026/01/01 00:00";
  run(st, [&] {
    Trajectory s;
    const MotionPlan plan = plan_chain(d, robot, s);
    benchmark::DoNotOptimize(motoman::write(plan, o));
    benchmark::DoNotOptimize(format_trajectory_csv(s));
  });
}
#define SIZES ->Arg(1500)->Arg(15000)->Arg(150000)->Unit(benchmark::kMillisecond)
BENCHMARK(BM_Baseline_CopyPoses) SIZES;
BENCHMARK(BM_GlitchesAndGapFill) SIZES;
BENCHMARK(BM_SmoothThesis) SIZES;
BENCHMARK(BM_SmoothTimeSpline) SIZES;
BENCHMARK(BM_Segment) SIZES;
BENCHMARK(BM_WriteMotoman) SIZES;
BENCHMARK(BM_FormatTrajectoryCsv) SIZES;
BENCHMARK(BM_ChainToPlan) SIZES;
BENCHMARK(BM_Chain) SIZES;

// Growth ratios, and the chain against the baseline copy of the same size (CPU time: the machine
// is shared).
void print_ratios(const bench::RunTimes& rt) {
  std::printf(
      "\n== CPU time, growth per 10x step (time ratio; 10 = linear, goal <= 11) and against the "
      "baseline copy of the same size ==\n");
  static const std::map<size_t, double> none;
  const auto b = rt.sized.find("BM_Baseline_CopyPoses");
  const auto& base = b == rt.sized.end() ? none : b->second;
  for (const auto& [name, t] : rt.sized) {
    if (!t.count(1500)) continue;
    std::printf("  %-24s 1500: %9.3f ms", name.c_str(), t.at(1500));
    if (t.count(15000)) std::printf("  15k/1.5k: %6.2f", t.at(15000) / t.at(1500));
    if (t.count(150000)) std::printf("  150k/15k: %6.2f", t.at(150000) / t.at(15000));
    for (size_t n : {size_t(1500), size_t(150000)})
      if (base.count(n) && t.count(n))
        std::printf("  x baseline at %zu: %8.1f", n, t.at(n) / base.at(n));
    std::printf("\n");
  }
  for (const char* chain : {"BM_ChainToPlan", "BM_Chain"}) {
    const auto c = rt.sized.find(chain);
    if (c != rt.sized.end() && c->second.count(1500))
      std::printf("  %s at 1500 poses: %.3f ms CPU (goal 5 ms)\n", chain, c->second.at(1500));
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Every size measured in the steady state of a heap that is reused: glibc maps allocations
  // over its mmap threshold (at most 32 MB) afresh each time, and on this VM the first touch of
  // each page costs ~10 us, so without this the 150k case (150 MB of nodes and plan steps) pays
  // page faults that the smaller sizes, served from the reused heap, do not.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  bool figures = true, bench = true;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--write-demo") == 0 && i + 1 < argc) {
      const std::string dir = argv[++i];
      const Demo& d = demo(0);
      write_text_file(dir + "/spray_poses.csv", format_pose_csv(d.poses));
      write_text_file(dir + "/spray_io.csv", format_io_csv(d.io));
      std::printf("wrote %s/spray_poses.csv (%zu poses) and %s/spray_io.csv (%zu events)\n",
                  dir.c_str(), d.poses.size(), dir.c_str(), d.io.size());
      return 0;
    }
    if (std::strcmp(argv[i], "--figures-only") == 0)
      bench = false;
    else if (std::strcmp(argv[i], "--no-figures") == 0)
      figures = false;
    else
      rest.push_back(argv[i]);
  }
  if (figures) {
    table_5_7();
    error_table();
    timing_fidelity();
    backends();
    std::fflush(stdout);
  }
  if (!bench) return 0;
  int n = int(rest.size());
  benchmark::Initialize(&n, rest.data());
  bench::RatioReporter reporter(bench::RatioReporter::Clock::cpu, print_ratios);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
