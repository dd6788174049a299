// Writes a robot program's files into a folder, as one set (program_folder.hpp).
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mimic/packets/calibration_grid.hpp"
#include "mimic/packets/robot_program.hpp"
#include "mimic/packets/trajectory.hpp"
#include "mimic/program_files/program_folder.hpp"

namespace mimic::program_files {

// The files of one program set: the program's files byte for byte (binary: CRLF stays CRLF),
// then `extras` (name -> text: filtered.csv, raw.csv), then grid.csv when `grid` is given. Throws
// std::runtime_error when the program has no files or a name is not a plain file name, or when
// an extra collides with a program file.
std::vector<OutputFile> program_set(const RobotProgram& program,
                                    const std::map<std::string, std::string>& extras = {},
                                    const std::optional<CalibrationGrid>& grid = std::nullopt);

// Locks `dir`, replaces its program set with the program's files and returns their paths.
// Throws std::runtime_error naming the folder or file and the system's reason.
std::vector<std::filesystem::path> write_program(const RobotProgram& program,
                                                 const std::filesystem::path& dir);

}  // namespace mimic::program_files
