// program_files: writes a RobotProgram's files into `dir`, and the filtered and raw trajectories
// as dir/filtered.csv and dir/raw.csv and the calibration grid as dir/grid.csv when those optional
// inputs are connected, so that everything a run produces follows one `--set out.dir=DIR`. With
// the poses and the plan connected it also writes what the take report reads (poses.csv, io.csv,
// summary.yaml; mimic/report.hpp) and, unless `report: false`, the report itself as report.html.
#include <cstdio>
#include <mimic/calibration_grid.hpp>
#include <mimic/packets/calibration_grid.hpp>
#include <mimic/packets/motion_plan.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/packets/robot_program.hpp>
#include <mimic/packets/trajectory.hpp>
#include <mimic/plugin.hpp>
#include <mimic/program_files/program_files.hpp>
#include <mimic/program_text.hpp>
#include <mimic/report.hpp>
#include <mimic/run_summary.hpp>
#include <mimic/text_format.hpp>
#include <mimic/trajectory_io.hpp>
#include <optional>

namespace {

struct ProgramFilesOptions {
  std::string dir = "out";
  bool report = true;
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
    s.optional_input<mimic::MarkerPose>("poses", "every frame's pose, written as <dir>/poses.csv");
    s.optional_input<mimic::MotionPlan>(
        "plan", "the plan behind the program: its segments go into <dir>/summary.yaml");
    s.bind_path("dir", &Options::dir).doc("output folder, created when missing");
    s.bind("report", &Options::report)
        .doc("also write <dir>/report.html, the take report (mimic report), beside the program");
  }
  ProgramFiles(const mimic::StageContext&, const Options& o) : dir_(o.dir), report_(o.report) {}
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    if (in.packet.holds<mimic::RobotProgram>()) {
      const auto& prog = in.packet.get<mimic::RobotProgram>();
      const auto files = mimic::program_files::write_program(prog, dir_);
      size_t lines = 0;
      for (const auto& f : prog.files) lines += mimic::count_lines(f.content);
      // A line of the run's summary, not a warning.
      out.summary("files", mimic::strformat("%s: %s, %zu lines written to %s (run %s)",
                                            prog.language.c_str(),
                                            mimic::plural(files.size(), "file", "files").c_str(),
                                            lines, dir_.string().c_str(), prog.main_file.c_str()));
      ++programs_;
      program_ = prog;
    } else if (in.packet.holds<mimic::MarkerPose>()) {
      poses_.push_back(in.packet.get<mimic::MarkerPose>());
    } else if (in.packet.holds<mimic::MotionPlan>()) {
      plan_ = in.packet.get<mimic::MotionPlan>();
    } else if (in.packet.holds<mimic::CalibrationGrid>()) {
      // Kept until the end: grid.csv is written only beside a program that was written.
      grid_ = in.packet.get<mimic::CalibrationGrid>();
    } else {
      const char* file = *in.port_name == "raw" ? "raw.csv" : "filtered.csv";
      const auto& trajectory = in.packet.get<mimic::Trajectory>();
      mimic::write_text_file(dir_ / file, mimic::format_trajectory_csv(trajectory));
      if (*in.port_name == "raw" || io_.empty()) io_ = trajectory.io;
    }
  }
  void finish(mimic::Emitter& out) override {
    if (programs_ == 0) {
      out.warn("program_files: no program arrived; nothing written to " + dir_.string());
      return;
    }
    if (grid_) {
      mimic::write_text_file(dir_ / "grid.csv", mimic::format_grid_csv(grid_->nodes));
      out.summary("grid", mimic::strformat("%zu grid nodes written to %s", grid_->nodes.size(),
                                           (dir_ / "grid.csv").string().c_str()));
    }
    write_take_files(out);
  }

 private:
  std::filesystem::path dir_;
  size_t programs_ = 0;
  std::optional<mimic::CalibrationGrid> grid_;
  bool report_ = true;
  std::optional<mimic::RobotProgram> program_;
  std::optional<mimic::MotionPlan> plan_;
  std::vector<mimic::MarkerPose> poses_;
  std::vector<mimic::IoEvent> io_;

  // What the take report reads beside the program, then the report (thesis §4.4: the operator
  // checks the path and the program before the robot moves).
  void write_take_files(mimic::Emitter& out) {
    if (!poses_.empty()) mimic::write_text_file(dir_ / "poses.csv", mimic::format_pose_csv(poses_));
    mimic::write_text_file(dir_ / "io.csv", mimic::format_io_csv(io_));
    mimic::write_text_file(dir_ / "summary.yaml",
                           mimic::report::format_summary(*program_, plan_ ? &*plan_ : nullptr));
    if (!report_) return;
    try {
      mimic::report::write_report(dir_, dir_ / "report.html");
    } catch (const std::exception& e) {
      // The program is written and valid; a report that cannot be made must not hide it.
      out.warn(std::string("program_files: no report.html: ") + e.what());
    }
  }
};

}  // namespace

MIMIC_PLUGIN("program_files", "robot program file sink") { registrar.add_stage<ProgramFiles>(); }
