// A program in a robot's own language: a set of named text files ready for the controller.
#pragma once

#include <string>
#include <vector>

#include "mimic/packet.hpp"

namespace mimic {

struct TextFile {
  std::string name;     // file name without directory, e.g. "MIMIC.JBI"
  std::string content;  // exact bytes, including the language's line endings
};

struct RobotProgram {
  std::string language;  // "motoman_inform", "abb_rapid", ...
  std::vector<TextFile> files;
};
MIMIC_PACKET_TYPE(RobotProgram, "robot_program");

}  // namespace mimic
