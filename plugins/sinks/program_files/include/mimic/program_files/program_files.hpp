// Writes a robot program's files into a folder.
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

}  // namespace mimic::program_files
