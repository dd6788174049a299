// The calibration grid as a packet: the nodes a grid program visits, in visiting order (thesis
// §4.2). The program_files sink writes it beside the program as grid.csv, so that the capture is
// paired with exactly the nodes the robot was sent to.
#pragma once

#include <vector>

#include "mimic/calibration_grid.hpp"
#include "mimic/packet.hpp"

namespace mimic {

struct CalibrationGrid {
  std::vector<GridNode> nodes;  // frame = visiting index, position in the robot base frame
};
MIMIC_PACKET_TYPE(CalibrationGrid, "calibration_grid");

}  // namespace mimic
