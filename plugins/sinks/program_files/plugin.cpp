// program_files: writes a RobotProgram's files into `dir`, and the filtered and raw trajectories
// as dir/filtered.csv and dir/raw.csv and the calibration grid as dir/grid.csv when those optional
// inputs are connected, so that everything a run produces follows one `--set out.dir=DIR`.
#include <cstdio>
#include <map>
#include <mimic/calibration_grid.hpp>
#include <mimic/packets/calibration_grid.hpp>
#include <mimic/packets/robot_program.hpp>
#include <mimic/packets/trajectory.hpp>
#include <mimic/plugin.hpp>
#include <mimic/program_files/program_files.hpp>
#include <mimic/program_files/program_folder.hpp>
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
  // The folder is locked from the start, so that a second run into it is refused before it
  // does any work.
  ProgramFiles(const mimic::StageContext&, const Options& o) : folder_(o.dir) {}
  void process(const mimic::Input& in, mimic::Emitter&) override {
    if (in.packet.holds<mimic::RobotProgram>()) {
      program_ = in.packet.get<mimic::RobotProgram>();
    } else if (in.packet.holds<mimic::CalibrationGrid>()) {
      grid_ = in.packet.get<mimic::CalibrationGrid>();
    } else {
      const char* file = *in.port_name == "raw" ? "raw.csv" : "filtered.csv";
      extras_[file] = mimic::format_trajectory_csv(in.packet.get<mimic::Trajectory>());
    }
  }
  // Everything goes in one step at the end: the program, the trajectories beside it and the grid
  // it visits are one set, and a controller never sees a part of it (ProgramFolder).
  void finish(mimic::Emitter& out) override {
    if (!program_) {
      out.warn("program_files: no program arrived; nothing written to " + folder_.dir().string());
      return;
    }
    const auto files = mimic::program_files::program_set(*program_, extras_, grid_);
    folder_.commit(files);
    size_t lines = 0;
    for (const auto& f : program_->files) lines += mimic::count_lines(f.content);
    // A summary, not a warning: straight to stderr like the runtime's progress lines.
    std::fprintf(stderr,
                 "program_files: %s: %zu positions, %zu files, %zu lines written to %s (run %s)\n",
                 program_->language.c_str(), program_->positions, program_->files.size(), lines,
                 folder_.dir().string().c_str(), program_->main_file.c_str());
    if (grid_)
      std::fprintf(stderr, "program_files: %zu grid nodes written to %s\n", grid_->nodes.size(),
                   (folder_.dir() / "grid.csv").string().c_str());
  }

 private:
  mimic::program_files::ProgramFolder folder_;
  std::optional<mimic::RobotProgram> program_;
  std::map<std::string, std::string> extras_;  // filtered.csv, raw.csv
  std::optional<mimic::CalibrationGrid> grid_;
};

}  // namespace

MIMIC_PLUGIN("program_files", "robot program file sink") { registrar.add_stage<ProgramFiles>(); }
