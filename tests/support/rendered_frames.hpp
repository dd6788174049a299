// Camera image files for the tests that run a real `mimic run` over images: the synthetic rig
// renders the demonstrator's spray pass through the true rig into PNG sequences (image_writer:
// <dir>/cam<i>/<frame, 6 digits>.png), and a test links the frames it wants into a folder of its
// own, where it may break one.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "support/command.hpp"

namespace mimic_test {

// The resources every image pipeline of these tests names: the demonstrator's rig and marker.
inline std::string demonstrator_resources() {
  const std::string src = MIMIC_SOURCE_DIR;
  return "resources:\n"
         "  rig: {kind: rig_calibration, calibration: " +
         src +
         "/pipelines/rigs/demonstrator.yaml}\n"
         "  marker: {kind: marker_model, file: " +
         src + "/pipelines/markers/dodecahedron20.yaml}\n";
}

// Renders `count` frame sets of the spray pass into dir/cam0, dir/cam1; the command's result.
inline CommandResult render_frames(const std::filesystem::path& dir, int count) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "render.yaml")
      << "version: 1\n"
      << demonstrator_resources()
      << "stages:\n"
         "  source: {plugin: synthetic_rig, scenario: spray, rig: rig, marker: marker, "
         "frame_count: "
      << count
      << "}\n"
         "  frames: {plugin: image_writer, inputs: {frames: source.frames}, dir: .}\n";
  return run_command("cd " + dir.string() + " && " + MIMIC_CLI + " run render.yaml --quiet");
}

inline std::string frame_file(int frame) {
  std::string n = std::to_string(frame);
  return std::string(6 - n.size(), '0') + n + ".png";
}

// Links frames [first, first + count) of both cameras of `rendered` into to/cam0, to/cam1.
inline void link_frames(const std::filesystem::path& rendered, const std::filesystem::path& to,
                        int first, int count) {
  for (const char* cam : {"cam0", "cam1"}) {
    std::filesystem::create_directories(to / cam);
    for (int f = first; f < first + count; ++f)
      std::filesystem::create_symlink(rendered / cam / frame_file(f), to / cam / frame_file(f));
  }
}

// Replaces camera 0's file of `frame` in `dir` by its first 300 bytes: a PNG cut short, which
// image_files cannot decode.
inline void break_frame(const std::filesystem::path& dir, int frame) {
  const auto file = dir / "cam0" / frame_file(frame);
  const std::string head = read_file(file).substr(0, 300);
  std::filesystem::remove(file);
  std::ofstream(file, std::ios::binary) << head;
}

}  // namespace mimic_test
