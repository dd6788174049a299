#include "mimic/program_files/program_files.hpp"

#include <stdexcept>

#include "mimic/trajectory_io.hpp"

namespace mimic::program_files {
namespace fs = std::filesystem;

std::vector<fs::path> write_program(const RobotProgram& program, const fs::path& dir) {
  if (program.files.empty())
    throw std::runtime_error("the " + program.language + " program has no files to write");
  for (const auto& f : program.files) {
    if (f.name.empty() || f.name == "." || f.name == ".." ||
        f.name.find_first_of("/\\") != std::string::npos)
      throw std::runtime_error("refusing the program file name '" + f.name +
                               "': it must be a plain file name");
  }
  std::vector<fs::path> written;
  for (const auto& f : program.files) {
    write_text_file(dir / f.name, f.content);
    written.push_back(dir / f.name);
  }
  return written;
}

}  // namespace mimic::program_files
