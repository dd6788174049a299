// What the benchmarks share: the source tree and the demonstrator cell they measure on.
#pragma once

#include <cstdlib>
#include <mimic/marker_model.hpp>
#include <mimic/rig_calibration.hpp>
#include <string>

namespace mimic::bench {

// The source tree the build was configured from; $MIMIC_SOURCE_DIR points a moved build elsewhere.
inline std::string source_dir() {
  if (const char* s = std::getenv("MIMIC_SOURCE_DIR")) return s;
  return MIMIC_SOURCE_DIR;
}

// The thesis' demonstrator cell (§5.1): two cameras, the 20-LED dodecahedron marker.
inline RigCalibration demonstrator_rig() {
  return read_rig_calibration(source_dir() + "/pipelines/rigs/demonstrator.yaml");
}
inline MarkerModel demonstrator_marker() {
  return read_marker_model(source_dir() + "/pipelines/markers/dodecahedron20.yaml");
}

}  // namespace mimic::bench
