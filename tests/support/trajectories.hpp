// Trajectories made by hand for the stage tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "mimic/packets/trajectory.hpp"

namespace mimic_test {

// n samples at 25 Hz along x from (800, y_mm, 200) mm at speed_mm_s: one straight piece.
inline mimic::Trajectory straight_line(int n, double speed_mm_s, double y_mm = 0.0) {
  mimic::Trajectory t;
  t.pieces.emplace_back();
  for (int i = 0; i < n; ++i) {
    mimic::TrajectorySample s;
    s.frame = i;
    s.t_s = i * 0.04;
    s.position_mm = {800.0 + speed_mm_s * s.t_s, y_mm, 200.0};
    t.pieces[0].push_back(s);
  }
  t.period_s = 0.04;
  return t;
}

// A pose CSV of n rows at 25 Hz along x from (x0_mm, 0, 200) mm at 50 mm/s, of which only every
// `ok_every`-th row is tracked (1: every row), the others lost with "marker hidden".
inline void write_lossy_poses(const std::filesystem::path& file, int n, int ok_every,
                              double x0_mm = 900.0) {
  std::ofstream f(file);
  f << "frame,t,x,y,z,qw,qx,qy,qz,status\n";
  for (int i = 0; i < n; ++i) {
    f << i << "," << 0.04 * i << "," << x0_mm + 2.0 * i << ",0,200,0,1,0,0,";
    f << (i % ok_every == 0 ? "ok" : "lost: marker hidden") << "\n";
  }
}

// A pipeline from the pose file `poses.csv` beside it to a program set of `writer`: the offline
// chain with its defaults. `out_tail`: the rest of the program_files stage's map (its `dir`, ...).
inline std::string pose_file_to_program(const std::string& writer, const std::string& out_tail) {
  return "version: 1\nresources:\n  robot: {kind: robot}\nstages:\n"
         "  source: {plugin: pose_csv, path: poses.csv}\n"
         "  collect: {plugin: trajectory_accumulator, inputs: {poses: source.poses}}\n"
         "  fill: {plugin: gap_filler, inputs: {trajectory: collect.trajectory}}\n"
         "  segment: {plugin: segmenter, inputs: {trajectory: fill.trajectory}}\n"
         "  writer: {plugin: " +
         writer +
         ", inputs: {plan: segment.plan}}\n"
         "  out: {plugin: program_files, inputs: {program: writer.program" +
         out_tail + "}\n";
}

}  // namespace mimic_test
