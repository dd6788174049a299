// The calibrations the demonstration tracks with (pipelines/rigs/demonstrator-estimated.yaml and
// its 4-camera sibling) are estimated from the synthetic grid capture of the true cell, and the
// shipped files are current: pipelines/rigs/make_estimated_rig.sh, re-run, writes calibrations
// that project the workspace onto the same pixels. They are estimates, not copies of the truth.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <mimic/geometry/camera.hpp>
#include <mimic/rig_calibration.hpp>

namespace fs = std::filesystem;

namespace {

const fs::path kSource(MIMIC_SOURCE_DIR);

// Largest pixel distance between the projections of the two rigs of points over the workspace
// (700..1700, -500..500, 0..400 mm, grown by the marker radius), over every camera.
double max_projection_difference_px(const mimic::RigCalibration& a,
                                    const mimic::RigCalibration& b) {
  EXPECT_EQ(a.cameras.size(), b.cameras.size());
  double worst = 0.0;
  for (size_t c = 0; c < std::min(a.cameras.size(), b.cameras.size()); ++c)
    for (double x = 650; x <= 1750; x += 110)
      for (double y = -550; y <= 550; y += 110)
        for (double z = -50; z <= 450; z += 100) {
          const auto pa = mimic::project(a.cameras[c], {x, y, z});
          const auto pb = mimic::project(b.cameras[c], {x, y, z});
          if (!pa || !pb) return 1e9;
          worst = std::max(worst, (*pa - *pb).norm());
        }
  return worst;
}

// Re-runs the script for one calibration (the two take minutes each, and apart they run in
// parallel) and compares it with the shipped file and with the truth.
void check_estimated(const char* estimated, const char* truth) {
  const fs::path out =
      fs::temp_directory_path() / ("mimic-estimated-" + std::to_string(getpid()) + "-" + estimated);
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string name = fs::path(estimated).stem().string();
  const std::string cmd = "sh " + (kSource / "pipelines/rigs/make_estimated_rig.sh").string() +
                          " " + MIMIC_CLI + " " + out.string() + " " + name + " 2>&1";
  std::string log;
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr) << cmd;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) log.append(buf, n);
  ASSERT_EQ(pclose(pipe), 0) << log;
  const auto shipped = mimic::read_rig_calibration(kSource / "pipelines/rigs" / estimated);
  const auto fresh = mimic::read_rig_calibration(out / estimated);
  const auto true_cell = mimic::read_rig_calibration(kSource / "pipelines/rigs" / truth);
  // Current: the seeded capture and the fit reproduce the shipped file.
  const double rerun = max_projection_difference_px(shipped, fresh);
  EXPECT_LT(rerun, 1e-3) << estimated
                         << " is not current: run pipelines/rigs/make_estimated_rig.sh";
  // Estimated: close to the truth over the workspace, but not the truth's numbers.
  const double to_truth = max_projection_difference_px(shipped, true_cell);
  EXPECT_LT(to_truth, 0.5) << estimated;
  EXPECT_GT((shipped.cameras[0].K - true_cell.cameras[0].K).norm(), 1e-6) << estimated;
  std::printf("%s: re-run differs by %.2g px, the true cell by %.3f px (max over the workspace)\n",
              estimated, rerun, to_truth);
  fs::remove_all(out);
}

}  // namespace

TEST(EstimatedRig, TwoCameraCalibrationIsCurrentAndEstimated) {
  check_estimated("demonstrator-estimated.yaml", "cell-true.yaml");
}

TEST(EstimatedRig, FourCameraCalibrationIsCurrentAndEstimated) {
  check_estimated("demonstrator-4cam-estimated.yaml", "cell-true-4cam.yaml");
}
