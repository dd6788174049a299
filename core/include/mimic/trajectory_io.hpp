// Trajectory and I/O files. One format for everyone who reads or
// writes them: the `pose_csv` / `io_csv` sources, the `trajectory_csv` sink, and the
// `program_files` sink when it writes DIR/filtered.csv.
//
// Pose CSV: a header line, then one pose per line. Columns are found by name, extra columns are
// ignored:   frame,t,x,y,z,qw,qx,qy,qz,status,...     (t in s, x/y/z in mm, status ok|lost)
// Trajectory CSV (written; also DIR/filtered.csv): the pose CSV's columns plus the speed,
//   frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px,speed_mm_s,source
//   status is `ok` for every written sample, leds and rms_px are empty, `source` is
//   tracked|filled|smoothed.
// I/O CSV: t,signal,value   (t in s, value a number; 0/1 for digital signals)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mimic/packets/io_event.hpp"
#include "mimic/packets/pose.hpp"
#include "mimic/packets/trajectory.hpp"

namespace mimic {

// Throw std::runtime_error naming the file and line on a missing column, an unparsable or
// non-finite number, a non-unit quaternion (|q| off by more than 1e-3; it is normalised otherwise).
std::vector<MarkerPose> read_pose_csv(const std::filesystem::path& file);
std::vector<MarkerPose> parse_pose_csv(const std::string& text, const std::string& where);
std::vector<IoEvent> read_io_csv(const std::filesystem::path& file);
std::vector<IoEvent> parse_io_csv(const std::string& text, const std::string& where);

// Every piece in order; pieces are separated by nothing (a reader sees the time jump).
std::string format_trajectory_csv(const Trajectory& trajectory);
std::string format_pose_csv(const std::vector<MarkerPose>& poses);
std::string format_io_csv(const std::vector<IoEvent>& events);
// Writes `text` to `file` byte for byte, creating the parent folder; throws naming the folder or
// file and the system's reason on failure.
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace mimic
