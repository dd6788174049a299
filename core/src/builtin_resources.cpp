#include "builtin_resources.hpp"

#include "mimic/registry.hpp"

namespace mimic {

void register_builtin_resources(Registrar& registrar) {
  register_rig_calibration_resource(registrar);
  register_marker_model_resource(registrar);
  register_robot_cell_resource(registrar);
}

}  // namespace mimic
