// The synthetic cell's calibration grid capture (thesis §4.2, §5.2.1): the scenario's nodes against
// mimic::grid_nodes and the robot's workspace, the robot positioning error against its parameter,
// bad boxes, the point LED, and the capture written by pipelines/render-calibration-grid.yaml
// checked by an independent Python/OpenCV reference (blob count, spot position against
// cv2.projectPoints through the true distorted cameras, triangulated positions against grid.csv).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mimic/calibration_grid.hpp>
#include <mimic/harness.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/packets/led_truth.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/rig_calibration.hpp>
#include <mimic/robot_cell.hpp>
#include <mimic/synthetic_rig/render.hpp>
#include <mimic/synthetic_rig/scenario.hpp>
#include <sstream>

#include "support/command.hpp"

namespace fs = std::filesystem;
using mimic::testing::StageHarness;

using namespace mimic_test;

namespace {

const fs::path kSource(MIMIC_SOURCE_DIR);

// Renders the grid capture into `dir` through the real pipeline and command.
CommandResult render_capture(const fs::path& dir, const std::string& extra) {
  return run_command(std::string(MIMIC_CLI) + " run " +
                     (kSource / "pipelines/render-calibration-grid.yaml").string() +
                     " --quiet --set frames.dir=" + dir.string() +
                     " --set source.write_grid=" + (dir / "grid.csv").string() +
                     " --set source.write_calibration=" + (dir / "calibration-true.yaml").string() +
                     " --set truth.path=" + (dir / "truth.csv").string() + " " + extra);
}

std::map<std::string, double> reference(const fs::path& dir, double threshold_dn) {
  const CommandResult r = run_command(std::string(MIMIC_REFERENCE_PYTHON) + " " +
                                      (kSource / "tests/sim/reference_grid_capture.py").string() +
                                      " " + dir.string() + " " + std::to_string(threshold_dn));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return key_values(r.output);
}

std::vector<mimic::GridNode> default_nodes() {
  const mimic::RobotCell robot;  // the `robot` resource's defaults
  return mimic::grid_nodes(robot.workspace_min_mm, robot.workspace_max_mm, 100.0);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(CalibrationGridScenario, OneFramePerNodeOfTheRobotsWorkspace) {
  const auto s = mimic::sim::calibration_grid_scenario({});
  const auto nodes = default_nodes();
  ASSERT_EQ(nodes.size(), 605u);  // 11 x 11 x 5 over the demonstrator's workspace
  ASSERT_EQ(s.grid.size(), nodes.size());
  ASSERT_EQ(s.frame_t_s.size(), nodes.size());
  for (size_t k = 0; k < nodes.size(); ++k) {
    EXPECT_EQ(s.grid[k].frame, static_cast<int>(k));
    EXPECT_EQ(s.frame_index[k], static_cast<int64_t>(k));
    EXPECT_EQ(s.grid[k].position_mm, nodes[k].position_mm) << "node " << k;
    if (k > 0) {
      EXPECT_GT(s.frame_t_s[k], s.frame_t_s[k - 1]);
    }
    // The LED is within a few noise sigmas of its node, over the whole exposure.
    for (double dt : {0.0, 0.0015, 0.003})
      EXPECT_LT((s.pose_at(s.frame_t_s[k] + dt).position_mm - nodes[k].position_mm).norm(), 0.7)
          << "frame " << k;
  }
}

TEST(CalibrationGridScenario, RobotNoiseHasTheStatisticsOfItsParameter) {
  for (double sigma : {0.1, 0.5}) {
    mimic::sim::ScenarioOptions o;
    o.robot_noise_mm = sigma;
    const auto s = mimic::sim::calibration_grid_scenario(o);
    const size_t n = s.grid.size();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d e = s.pose_at(s.frame_t_s[k]).position_mm - s.grid[k].position_mm;
      sum += e;
      sum2 += e.cwiseProduct(e);
    }
    const Eigen::Vector3d mean = sum / n;
    for (int a = 0; a < 3; ++a) {
      const double sd = std::sqrt(sum2[a] / n - mean[a] * mean[a]);
      // n = 605: the mean within 4 standard errors of 0, the std within 12 % (4 s.e.).
      EXPECT_LT(std::abs(mean[a]), 4.0 * sigma / std::sqrt(double(n))) << "axis " << a;
      EXPECT_NEAR(sd, sigma, 0.12 * sigma) << "axis " << a;
    }
  }
  // No noise: the LED is at the node; another seed: other errors.
  mimic::sim::ScenarioOptions exact;
  exact.robot_noise_mm = 0.0;
  const auto s0 = mimic::sim::calibration_grid_scenario(exact);
  for (size_t k = 0; k < s0.grid.size(); ++k)
    EXPECT_EQ(s0.pose_at(s0.frame_t_s[k]).position_mm, s0.grid[k].position_mm);
  mimic::sim::ScenarioOptions a, b;
  b.seed = 2;
  const auto sa = mimic::sim::calibration_grid_scenario(a);
  const auto sb = mimic::sim::calibration_grid_scenario(b);
  EXPECT_NE(sa.pose_at(0.0).position_mm, sb.pose_at(0.0).position_mm);
  EXPECT_EQ(sa.pose_at(0.0).position_mm,
            mimic::sim::calibration_grid_scenario(a).pose_at(0.0).position_mm);
}

TEST(CalibrationGridScenario, BadBoxesAreRefusedWithTheBox) {
  auto bad = [](auto change) {
    mimic::sim::ScenarioOptions o;
    change(o);
    return error_of([&] { mimic::sim::calibration_grid_scenario(o); });
  };
  const std::string spacing = bad([](auto& o) { o.grid_spacing_mm = 0.0; });
  EXPECT_NE(spacing.find("calibration grid"), std::string::npos) << spacing;
  EXPECT_NE(spacing.find("spacing"), std::string::npos) << spacing;
  EXPECT_NE(bad([](auto& o) { o.grid_spacing_mm = -100.0; }).find("spacing"), std::string::npos);
  EXPECT_NE(bad([](auto& o) { o.grid_spacing_mm = std::nan(""); }).find("spacing"),
            std::string::npos);
  const std::string empty = bad([](auto& o) { o.grid_max_mm.x() = 600.0; });  // max < min
  EXPECT_NE(empty.find("empty"), std::string::npos) << empty;
  EXPECT_NE(empty.find("[700, -500, 0]"), std::string::npos) << empty;
  EXPECT_NE(bad([](auto& o) { o.grid_min_mm.z() = std::nan(""); }).find("empty"),
            std::string::npos);
  const std::string huge = bad([](auto& o) { o.grid_spacing_mm = 1.0; });
  EXPECT_NE(huge.find("million"), std::string::npos) << huge;
  EXPECT_NE(bad([](auto& o) { o.robot_noise_mm = -0.1; }).find("noise"), std::string::npos);
  // A box thinner than the spacing is one layer of nodes, not an error (a flat box is the
  // calibration's business: it refuses coplanar nodes).
  mimic::sim::ScenarioOptions flat;
  flat.grid_max_mm.z() = 50.0;
  EXPECT_EQ(mimic::sim::calibration_grid_scenario(flat).grid.size(), 121u);
}

TEST(CalibrationGridPlugin, BadParametersAreClearErrors) {
  auto with = [](const std::string& params) {
    return error_of([&] {
      StageHarness h("synthetic_rig", params);
      h.resource("rig", "rig_calibration",
                 "calibration: " + (kSource / "pipelines/rigs/cell-true.yaml").string());
      h.resource("marker", "marker_model",
                 "file: " + (kSource / "pipelines/markers/dodecahedron20.yaml").string());
      h.run_source(3);
    });
  };
  const std::string two = with("{scenario: calibration_grid, grid_min_mm: [700, -500]}");
  EXPECT_NE(two.find("grid_min_mm needs 3 values"), std::string::npos) << two;
  const std::string empty = with(
      "{scenario: calibration_grid, grid_min_mm: [700, -500, 500], grid_max_mm: [1700, 500, "
      "400]}");
  EXPECT_NE(empty.find("empty"), std::string::npos) << empty;
  const std::string spacing = with("{scenario: calibration_grid, grid_spacing_mm: 0}");
  EXPECT_NE(spacing.find("grid_spacing_mm"), std::string::npos) << spacing;  // range check
  const fs::path d = temp_dir("plugin");
  const std::string not_grid =
      with("{scenario: spray, write_grid: " + (d / "g.csv").string() + "}");
  EXPECT_NE(not_grid.find("write_grid needs scenario calibration_grid"), std::string::npos)
      << not_grid;
  EXPECT_FALSE(fs::exists(d / "g.csv"));
  // Through the command: validation errors exit 2, a box with no node exits 1, naming the box.
  const std::string cmd = std::string(MIMIC_CLI) + " run " +
                          (kSource / "pipelines/render-calibration-grid.yaml").string() +
                          " --set frames.dir=" + (d / "cli").string() +
                          " --set source.write_grid=" + (d / "cli/grid.csv").string() +
                          " --set source.write_calibration=" + (d / "cli/c.yaml").string() +
                          " --set truth.path=" + (d / "cli/truth.csv").string();
  const CommandResult r2 = run_command(cmd + " --set source.grid_spacing_mm=-5");
  EXPECT_EQ(r2.exit_code, 2) << r2.output;
  const CommandResult r1 = run_command(cmd + " --set source.grid_max_mm=[1700,500,-1]");
  EXPECT_EQ(r1.exit_code, 1) << r1.output;
  EXPECT_NE(r1.output.find("calibration grid from [700, -500, 0] to [1700, 500, -1]"),
            std::string::npos)
      << r1.output;
  EXPECT_FALSE(fs::exists(d / "cli/grid.csv"));
}

TEST(CalibrationGridPlugin, OneLitLedSeenFromEveryDirectionAndGridCsvOfTheFrames) {
  const fs::path d = temp_dir("led");
  StageHarness h("synthetic_rig",
                 "{scenario: calibration_grid, frame_count: 30, noise: false, "
                 "calibration_led: red, write_grid: " +
                     (d / "grid.csv").string() + "}");
  h.resource("rig", "rig_calibration",
             "calibration: " + (kSource / "pipelines/rigs/cell-true-4cam.yaml").string());
  h.resource("marker", "marker_model",
             "file: " + (kSource / "pipelines/markers/dodecahedron20-narrow.yaml").string());
  h.run_source();
  const auto truth = h.outputs<mimic::LedTruth>("led_truth");
  const auto frames = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(truth.size(), 30u);
  // Four cameras, two facing the other two: a point source is visible to all of them (a marker
  // LED, whatever its cone, never faces cameras on both sides).
  for (const auto& t : truth) {
    ASSERT_EQ(t.cameras.size(), 4u);
    for (const auto& cam : t.cameras) {
      ASSERT_EQ(cam.size(), 1u);
      EXPECT_TRUE(cam[0].visible) << "frame " << t.frame;
    }
  }
  // Red: the red channel of the Bayer mosaic carries the spot.
  const auto& img = frames[3].cameras[0].image;
  const auto& px = truth[3].cameras[0][0].pixel;
  const int x = static_cast<int>(std::lround(px.x())) & ~1,
            y = static_cast<int>(std::lround(px.y())) & ~1;
  EXPECT_GT(img.row(y)[x], 4 * img.row(y + 1)[x + 1]);  // R (even, even) against B (odd, odd)
  // grid.csv holds the 30 frames rendered, at the nominal nodes.
  const auto written = mimic::read_grid_csv(d / "grid.csv");
  const auto nodes = default_nodes();
  ASSERT_EQ(written.size(), 30u);
  for (size_t k = 0; k < written.size(); ++k) {
    EXPECT_EQ(written[k].frame, static_cast<int>(k));
    EXPECT_LT((written[k].position_mm - nodes[k].position_mm).norm(), 1e-9);
  }
}

// The capture as the calibration reads it, checked by the Python/OpenCV reference.
TEST(CalibrationGridCapture, SpotsLandWhereOpenCvProjectsTheTrueLed) {
  const fs::path d = temp_dir("capture");
  const CommandResult r = render_capture(d, "");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // grid.csv: every node of grid_nodes over the robot's workspace, frame k = node k.
  const auto grid = mimic::read_grid_csv(d / "grid.csv");
  const auto nodes = default_nodes();
  ASSERT_EQ(grid.size(), nodes.size());
  for (size_t k = 0; k < grid.size(); ++k) {
    EXPECT_EQ(grid[k].frame, nodes[k].frame);
    EXPECT_LT((grid[k].position_mm - nodes[k].position_mm).norm(), 1e-9) << "node " << k;
  }
  // The true calibration written is the true cell.
  const auto cal = mimic::read_rig_calibration(d / "calibration-true.yaml");
  const auto ref = mimic::read_rig_calibration(kSource / "pipelines/rigs/cell-true.yaml");
  ASSERT_EQ(cal.cameras.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    EXPECT_LT((cal.cameras[c].dist - ref.cameras[c].dist).norm(), 1e-12);
    EXPECT_GT(cal.cameras[c].dist.norm(), 0.05);  // a real lens
  }
  auto kv = reference(d, 20.0);
  ASSERT_EQ(kv["frames"], 605);
  for (int c = 0; c < 2; ++c) {
    const std::string cam = "cam" + std::to_string(c);
    EXPECT_EQ(kv[cam + "_images"], 605) << "image k of the sorted glob is frame k";
    // One LED per image: never two blobs; one wherever the LED projects into the image.
    EXPECT_EQ(kv[cam + "_many_blobs"], 0);
    EXPECT_EQ(kv[cam + "_one_blob"], kv[cam + "_in_view"]);
    EXPECT_GT(kv[cam + "_in_view"], 600);
  }
  // Default noise (shot, read, Bayer mosaic): centroids within a few hundredths of a pixel of
  // OpenCV's projection of the true LED through the true distorted camera.
  EXPECT_LT(kv["err_mean_px"], 0.07);
  EXPECT_LT(kv["err_max_px"], 0.25);
  // The robot's positioning error (0.1 mm per axis): the true LED lies off grid.csv by it.
  for (const char* a : {"x", "y", "z"})
    EXPECT_NEAR(kv[std::string("truth_minus_grid_std_") + a + "_mm"], 0.1, 0.012) << a;
  std::printf(
      "calibration grid, default noise: spot vs cv2.projectPoints mean %.4f px, rms %.4f px, max "
      "%.4f px; triangulated vs true LED mean %.3f mm, max %.3f mm\n",
      kv["err_mean_px"], kv["err_rms_px"], kv["err_max_px"], kv["truth_err_mean_mm"],
      kv["truth_err_max_mm"]);
}

TEST(CalibrationGridCapture, NoiseFreeSpotsAndTheRobotErrorSeenByTriangulation) {
  // No image noise, 2 mm of robot error: the LED triangulated from the images (by OpenCV) lies
  // off the grid.csv node by the robot's error, not by the image's.
  const fs::path d = temp_dir("robot_noise");
  const CommandResult r =
      render_capture(d,
                     "--set source.noise=false --set source.pixel_format=rgb8 "
                     "--set source.robot_noise_mm=2 --set source.frame_count=300");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto kv = reference(d, 5.0);
  ASSERT_EQ(kv["triangulated"], 300);
  EXPECT_LT(kv["err_mean_px"], 0.012);
  EXPECT_LT(kv["err_max_px"], 0.04);
  EXPECT_LT(kv["truth_err_max_mm"], 0.3);
  for (const char* a : {"x", "y", "z"}) {
    // n = 300: the std within 16 % (4 s.e.), the mean within 4 s.e. of 0.
    EXPECT_NEAR(kv[std::string("grid_std_") + a + "_mm"], 2.0, 0.32) << a;
    EXPECT_LT(std::abs(kv[std::string("grid_mean_") + a + "_mm"]), 4 * 2.0 / std::sqrt(300.0)) << a;
  }
  std::printf("noise-free: spot vs cv2.projectPoints mean %.4f px, max %.4f px\n",
              kv["err_mean_px"], kv["err_max_px"]);
}

TEST(CalibrationGridPlugin, NodesOutOfViewGiveDarkImagesNotErrors) {
  // A row of nodes running out of the cameras' view to the side (x up to 5700 mm).
  StageHarness h("synthetic_rig",
                 "{scenario: calibration_grid, noise: false, grid_min_mm: [700, 0, 200], "
                 "grid_max_mm: [5700, 0, 200], grid_spacing_mm: 1000}");
  h.resource("rig", "rig_calibration",
             "calibration: " + (kSource / "pipelines/rigs/cell-true.yaml").string());
  h.resource("marker", "marker_model",
             "file: " + (kSource / "pipelines/markers/dodecahedron20.yaml").string());
  h.run_source();
  const auto truth = h.outputs<mimic::LedTruth>("led_truth");
  const auto frames = h.outputs<mimic::FrameSet>("frames");
  ASSERT_EQ(frames.size(), 6u);
  size_t dark = 0, lit = 0;
  for (size_t f = 0; f < frames.size(); ++f)
    for (size_t c = 0; c < 2; ++c) {
      const auto& t = truth[f].cameras[c][0];
      const auto& px = frames[f].cameras[c].image.pixels;
      const int peak = *std::max_element(px.begin(), px.end());
      if (t.in_image) {
        EXPECT_GT(peak, 40) << "frame " << f << " camera " << c;
        ++lit;
      } else {
        EXPECT_LE(peak, 3) << "frame " << f << " camera " << c;  // the black level only
        ++dark;
      }
    }
  EXPECT_GT(dark, 2u);
  EXPECT_GT(lit, 2u);
}
