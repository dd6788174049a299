// Resource kinds that live in core. Each is defined beside the type it loads.
#pragma once

#include "mimic/plugin.hpp"

namespace mimic {
void register_rig_calibration_resource(Registrar& registrar);  // rig_calibration.cpp
void register_marker_model_resource(Registrar& registrar);     // marker_model.cpp
void register_robot_cell_resource(Registrar& registrar);       // robot_cell.cpp
}  // namespace mimic
