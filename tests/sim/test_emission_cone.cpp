// The synthetic rig renders the emission cone of the marker file: frames rendered through
// pipelines/render-synthetic-frames.yaml with the 85, 75 and 60 deg variants of the demonstrator
// marker, checked by an independent Python/OpenCV reference that predicts from the angle between
// each LED's normal and its ray to the camera which LEDs are lit, and looks at their pixels.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "support/command.hpp"

namespace fs = std::filesystem;

using namespace mimic_test;

namespace {

const fs::path kSource(MIMIC_SOURCE_DIR);

// The orientations scenario (5 positions x 60 orientations, one frame each, no motion blur, no
// noise) with `marker`, checked by the reference.
std::map<std::string, double> render_and_check(const std::string& marker) {
  const fs::path d =
      fs::temp_directory_path() / ("mimic_cone_" + std::to_string(::getpid())) / marker;
  fs::remove_all(d);
  const fs::path file = kSource / "pipelines/markers" / (marker + ".yaml");
  const CommandResult r =
      run_command(std::string(MIMIC_CLI) + " run " +
                  (kSource / "pipelines/render-synthetic-frames.yaml").string() +
                  " --quiet --set frames.dir=" + d.string() +
                  " --set source.write_calibration=" + (d / "calibration.yaml").string() +
                  " --set truth.path=" + (d / "truth.csv").string() +
                  " --set source.scenario=orientations --set source.samples_per_pose=1"
                  " --set source.blur_samples=1 --set source.noise=false"
                  " --set source.pixel_format=rgb8 --set marker.file=" +
                  file.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const CommandResult ref =
      run_command(std::string(MIMIC_REFERENCE_PYTHON) + " " +
                  (kSource / "tests/sim/reference_emission_cone.py").string() + " " + d.string() +
                  " " + file.string());
  EXPECT_EQ(ref.exit_code, 0) << ref.output;
  fs::remove_all(d);
  return key_values(ref.output);
}

}  // namespace

TEST(EmissionCone, LedsAreLitExactlyInsideTheMarkerFilesCone) {
  std::map<double, double> per_view;
  for (const std::string marker :
       {"dodecahedron20", "dodecahedron20-75deg", "dodecahedron20-narrow"}) {
    auto kv = render_and_check(marker);
    ASSERT_EQ(kv["views"], 600) << marker;  // 300 frames x 2 cameras
    ASSERT_GT(kv["predicted_visible"], 1000) << marker;
    EXPECT_EQ(kv["missed"], 0) << marker << ": LEDs inside the cone not lit";
    EXPECT_EQ(kv["found_lit"], kv["predicted_visible"]) << marker;
    ASSERT_GT(kv["dark_checked"], 1000) << marker;
    EXPECT_EQ(kv["dark_but_lit"], 0) << marker << ": LEDs outside the cone lit";
    per_view[kv["half_angle_deg"]] = kv["visible_per_view_mean"];
    std::printf("%s: half-angle %g deg, %.2f LEDs visible per view (min %g)\n", marker.c_str(),
                kv["half_angle_deg"], kv["visible_per_view_mean"], kv["visible_per_view_min"]);
  }
  ASSERT_EQ(per_view.size(), 3u);
  // Narrower cones, fewer LEDs in view.
  EXPECT_LT(per_view[60], per_view[75]);
  EXPECT_LT(per_view[75], per_view[85]);
}
