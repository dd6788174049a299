#include "mimic/program_files/program_files.hpp"

#include <stdexcept>

#include "mimic/calibration_grid.hpp"

namespace mimic::program_files {
namespace fs = std::filesystem;

std::vector<OutputFile> program_set(const RobotProgram& program,
                                    const std::map<std::string, std::string>& extras,
                                    const std::optional<CalibrationGrid>& grid) {
  if (program.files.empty())
    throw std::runtime_error("the " + program.language + " program has no files to write");
  std::vector<OutputFile> set;
  for (const auto& f : program.files) {
    if (!plain_file_name(f.name))
      throw std::runtime_error("refusing the program file name '" + f.name +
                               "': it must be a plain file name");
    set.push_back({f.name, f.content});
  }
  auto add = [&](const std::string& name, std::string text) {
    for (const auto& f : set)
      if (f.name == name)
        throw std::runtime_error("the " + program.language + " program has a file named '" + name +
                                 "', which the trajectory or grid output also needs");
    set.push_back({name, std::move(text)});
  };
  for (const auto& [name, text] : extras) add(name, text);
  if (grid) add("grid.csv", format_grid_csv(grid->nodes));
  return set;
}

std::vector<fs::path> write_program(const RobotProgram& program, const fs::path& dir) {
  const auto set = program_set(program);
  ProgramFolder folder(dir);
  folder.commit(set);
  std::vector<fs::path> written;
  for (const auto& f : set) written.push_back(folder.dir() / f.name);
  return written;
}

}  // namespace mimic::program_files
