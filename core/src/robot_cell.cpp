// Placeholder until the domain issue fills it in.
#include "builtin_resources.hpp"

namespace mimic {
void register_robot_cell_resource(Registrar& registrar) { (void)registrar; }
}  // namespace mimic
