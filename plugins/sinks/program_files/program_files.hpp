// Writes a robot program's files into a folder, and optionally the filtered trajectory as
// DIR/filtered.csv (issue 5 points 9-10).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mimic/packets/robot_program.hpp"
#include "mimic/packets/trajectory.hpp"

namespace mimic::program_files {

// Creates `dir` (and its parents) and writes every file byte for byte (binary: CRLF stays CRLF).
// Throws std::runtime_error naming the folder or file and the system's reason; a file name with
// a path separator, "..", or empty is refused. Returns the paths written.
std::vector<std::filesystem::path> write_program(const RobotProgram& program,
                                                 const std::filesystem::path& dir);

// frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px,speed_mm_s: every sample of every piece in
// order, status `ok`; leds and rms_px are empty (a smoothed sample has no measurement of its own).
std::string format_filtered_csv(const Trajectory& trajectory);

// Writes one file (creating the folder); throws naming the file on failure.
void write_file(const std::filesystem::path& file, const std::string& content);

}  // namespace mimic::program_files
