// What the pose tests share: the demonstrator's rig and marker files, and the matcher set up for
// that marker (its yellow and red LEDs confusable, as in the shipped pipelines).
#pragma once

#include <filesystem>

#include "mimic/epipolar_matcher/epipolar_matching.hpp"
#include "mimic/marker_model.hpp"
#include "mimic/rig_calibration.hpp"

namespace pose_test {

namespace fs = std::filesystem;

inline const fs::path kSource = MIMIC_SOURCE_DIR;
inline const fs::path kRig2 = kSource / "pipelines/rigs/demonstrator.yaml";
inline const fs::path kRig4 = kSource / "pipelines/rigs/demonstrator-4cam.yaml";
inline const fs::path kMarker85 = kSource / "pipelines/markers/dodecahedron20.yaml";

// A rig, a marker and the matcher over them, with the marker's yellow and red confusable.
struct RigWorld {
  static mimic::epipolar::MatcherConfig mcfg(const mimic::MarkerModel& m) {
    mimic::epipolar::MatcherConfig c;
    c.confusable = {{m.colour_index("yellow"), m.colour_index("red")}};
    return c;
  }
  RigWorld(const fs::path& rig_file, const fs::path& marker_file)
      : rig(mimic::read_rig_calibration(rig_file)),
        marker(mimic::read_marker_model(marker_file)),
        matcher(rig.cameras, mcfg(marker)),
        yellow(marker.colour_index("yellow")),
        red(marker.colour_index("red")) {}
  mimic::RigCalibration rig;
  mimic::MarkerModel marker;
  mimic::epipolar::Matcher matcher;
  int yellow, red;
};

}  // namespace pose_test
