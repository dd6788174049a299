// program_files: writes a RobotProgram's files into `dir`, and the filtered and raw trajectories
// as dir/filtered.csv and dir/raw.csv and the calibration grid as dir/grid.csv when those optional
// inputs are connected, so that everything a run produces follows one `--set out.dir=DIR`.
#include <cstdio>
#include <mimic/calibration_grid.hpp>
#include <mimic/packets/calibration_grid.hpp>
#include <mimic/packets/robot_program.hpp>
#include <mimic/packets/trajectory.hpp>
#include <mimic/plugin.hpp>
#include <mimic/program_files/program_files.hpp>
#include <mimic/program_text.hpp>
#include <mimic/trajectory_io.hpp>
#include <optional>

namespace {

struct ProgramFilesOptions {
  std::string dir = "out";
};

class ProgramFiles : public mimic::Stage {
 public:
  using Options = ProgramFilesOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("program_files")
        .doc(
            "writes every file of a robot program into a folder (and the filtered and raw "
            "trajectories as filtered.csv and raw.csv, the calibration grid as grid.csv, when "
            "connected)");
    s.input<mimic::RobotProgram>("program", "the program to write");
    s.optional_input<mimic::Trajectory>("trajectory", "written as <dir>/filtered.csv");
    s.optional_input<mimic::Trajectory>("raw", "written as <dir>/raw.csv");
    s.optional_input<mimic::CalibrationGrid>(
        "grid", "the nodes a grid program visits, written as <dir>/grid.csv after the program");
    s.bind_path("dir", &Options::dir).output_folder().doc("output folder, created when missing");
  }
  ProgramFiles(const mimic::StageContext&, const Options& o) : dir_(o.dir) {}
  void process(const mimic::Input& in, mimic::Emitter&) override {
    if (in.packet.holds<mimic::RobotProgram>()) {
      const auto& prog = in.packet.get<mimic::RobotProgram>();
      const auto files = mimic::program_files::write_program(prog, dir_);
      size_t lines = 0;
      for (const auto& f : prog.files) lines += mimic::count_lines(f.content);
      // A summary, not a warning: straight to stderr like the runtime's progress lines.
      std::fprintf(
          stderr, "program_files: %s: %zu positions, %zu files, %zu lines written to %s (run %s)\n",
          prog.language.c_str(), prog.positions, files.size(), lines, dir_.string().c_str(),
          prog.main_file.c_str());
      ++programs_;
    } else if (in.packet.holds<mimic::CalibrationGrid>()) {
      // Kept until the end: grid.csv is written only beside a program that was written.
      grid_ = in.packet.get<mimic::CalibrationGrid>();
    } else {
      const char* file = *in.port_name == "raw" ? "raw.csv" : "filtered.csv";
      mimic::write_text_file(dir_ / file,
                             mimic::format_trajectory_csv(in.packet.get<mimic::Trajectory>()));
    }
  }
  void finish(mimic::Emitter& out) override {
    if (programs_ == 0) {
      out.warn("program_files: no program arrived; nothing written to " + dir_.string());
      return;
    }
    if (grid_) {
      mimic::write_text_file(dir_ / "grid.csv", mimic::format_grid_csv(grid_->nodes));
      std::fprintf(stderr, "program_files: %zu grid nodes written to %s\n", grid_->nodes.size(),
                   (dir_ / "grid.csv").string().c_str());
    }
  }

 private:
  std::filesystem::path dir_;
  size_t programs_ = 0;
  std::optional<mimic::CalibrationGrid> grid_;
};

}  // namespace

MIMIC_PLUGIN("program_files", "robot program file sink") { registrar.add_stage<ProgramFiles>(); }
