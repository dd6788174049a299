#include "program_files.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "mimic/program_text.hpp"

namespace mimic::program_files {
namespace fs = std::filesystem;

namespace {
void make_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error("cannot create the output folder '" + dir.string() + "': " +
                             (ec ? ec.message() : std::string("it exists and is not a folder")));
}
}  // namespace

void write_file(const fs::path& file, const std::string& content) {
  if (file.has_parent_path()) make_dir(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out)
    throw std::runtime_error("cannot write '" + file.string() + "': " + std::strerror(errno));
  out.write(content.data(), std::streamsize(content.size()));
  out.close();
  if (!out)
    throw std::runtime_error("writing '" + file.string() + "' failed: " + std::strerror(errno));
}

std::vector<fs::path> write_program(const RobotProgram& program, const fs::path& dir) {
  if (program.files.empty())
    throw std::runtime_error("the " + program.language + " program has no files to write");
  for (const auto& f : program.files) {
    if (f.name.empty() || f.name == "." || f.name == ".." ||
        f.name.find_first_of("/\\") != std::string::npos)
      throw std::runtime_error("refusing the program file name '" + f.name +
                               "': it must be a plain file name");
  }
  make_dir(dir);
  std::vector<fs::path> written;
  for (const auto& f : program.files) {
    write_file(dir / f.name, f.content);
    written.push_back(dir / f.name);
  }
  return written;
}

std::string format_filtered_csv(const Trajectory& trajectory) {
  std::string s = "frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px,speed_mm_s\n";
  for (const auto& piece : trajectory.pieces) {
    for (const auto& p : piece) {
      const auto& q = p.orientation;
      s += std::to_string(p.frame) + "," + format_fixed(p.t_s, 6) + "," +
           format_fixed(p.position_mm.x(), 4) + "," + format_fixed(p.position_mm.y(), 4) + "," +
           format_fixed(p.position_mm.z(), 4) + "," + format_fixed(q.w(), 8) + "," +
           format_fixed(q.x(), 8) + "," + format_fixed(q.y(), 8) + "," + format_fixed(q.z(), 8) +
           ",ok,,," + format_fixed(p.speed_mm_s, 3) + "\n";
    }
  }
  return s;
}

}  // namespace mimic::program_files
