// The live pipeline (pipelines/track-fake-cameras.yaml, the chain of track-cameras.yaml:
// aravis_camera -> led_blobs -> epipolar_matcher -> marker_pose -> poses_csv) against GigE Vision
// cameras: mimic-fake-cameras serves the synthetic rig's pictures from Aravis's GigE simulator on
// loopback addresses, and aravis_camera discovers and opens them over GVCP/GVSP as it would real
// cameras. Tracked poses are checked against the renderer's truth, joined by the trigger instant
// on the cameras' clock.
#include <algorithm>
#include <vector>

#include "live_support.hpp"

namespace {

using live::compare;
using live::losses_of;
using live::start_cameras;
using live::test_dir;
using live::track;

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in:\n" << text;
}

TEST(LivePipeline, TracksTheMarkerOverGigEVision) {
  const auto dir = test_dir();
  auto cams = start_cameras(dir / "truth.csv");
  // By device id: found through GigE Vision discovery, as a cell's cameras are.
  const auto r = track(cams->id_list(), dir / "poses.csv", "--set cameras.max_frames=100");
  ASSERT_EQ(cams->stop(), 0) << cams->output();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto poses = mimic::read_pose_csv(dir / "poses.csv");
  const auto truth = mimic::read_pose_csv(dir / "truth.csv");
  ASSERT_EQ(poses.size(), 100u) << r.output;
  const auto c = compare(poses, truth);
  // Tracking starts within the first frames and then holds (the thesis' cell: a pose in every
  // frame both cameras see); every tracked pose meets its trigger's truth.
  EXPECT_GE(c.ok, 90u) << r.output;
  EXPECT_EQ(c.matched, c.ok) << "poses whose time meets no trigger";
  EXPECT_LT(c.median(), 0.5);
  // On a loaded machine about 1 % of the frames reach one camera only, even with no loss
  // injected; such a pose comes from one view (within 10 mm, as in the loss test below), and
  // at most a few such poses lie beyond 3 mm.
  const auto over_3mm =
      std::count_if(c.error_mm.begin(), c.error_mm.end(), [](double e) { return e >= 3.0; });
  EXPECT_LE(over_3mm, 3) << "of " << c.error_mm.size();
  EXPECT_LT(c.max(), 10.0);
}

TEST(LivePipeline, PacketLossIsCountedPerCameraAndPosesStayRight) {
  // 0.2 % of the GVSP packets dropped by each camera: a 1024x768 frame is 50 data packets of
  // 16000 bytes plus leader and trailer, so about 1 - 0.998^52 = 10 % of each camera's frames
  // arrive incomplete (the simulator does not resend).
  const auto dir = test_dir();
  auto cams = start_cameras(dir / "truth.csv", {"--packet-loss", "0.002"});
  const auto r = track(cams->address_list(), dir / "poses.csv", "--set cameras.max_frames=150");
  ASSERT_EQ(cams->stop(), 0) << cams->output();
  ASSERT_EQ(r.exit_code, 0) << r.output;  // the run goes on
  const auto poses = mimic::read_pose_csv(dir / "poses.csv");
  ASSERT_EQ(poses.size(), 150u) << r.output;
  for (int cam = 0; cam < 2; ++cam) {
    const auto l = losses_of(r.output, cam);
    ASSERT_EQ(l.slots, 150) << "no loss report for camera " << cam << ":\n" << r.output;
    EXPECT_EQ(l.lost, l.incomplete + l.missed + l.discarded);
    EXPECT_GE(l.incomplete, 3) << r.output;
    EXPECT_LE(l.incomplete, 45) << r.output;
  }
  // Frames with one camera incomplete are tracked from the other camera's view, less exactly in
  // depth; none is a gross error (thesis Table 5.4: off by more than 10 mm).
  const auto c = compare(poses, mimic::read_pose_csv(dir / "truth.csv"));
  EXPECT_GE(c.ok, 100u) << r.output;
  EXPECT_EQ(c.matched, c.ok);
  EXPECT_LT(c.median(), 0.5);
  EXPECT_LT(c.max(), 10.0);
}

TEST(LivePipeline, CameraThatLeavesEndsTheRunAndKeepsTheTake) {
  const auto dir = test_dir();
  auto cams = start_cameras(dir / "truth.csv", {"--remove", "1@4"});
  const auto r = track(cams->address_list(), dir / "poses.csv");  // until it fails
  EXPECT_TRUE(cams->wait_for_line("removed 1", 1.0)) << cams->output();
  ASSERT_EQ(cams->stop(), 0) << cams->output();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::string camera1 = "camera '" + cams->cameras().at(1).address + "' (index 1)";
  expect_contains(r.output, camera1);
  expect_contains(r.output, "left the network");
  // The stages after the camera finished: the poses tracked until then are in the file.
  ASSERT_TRUE(std::filesystem::exists(dir / "poses.csv")) << r.output;
  const auto poses = mimic::read_pose_csv(dir / "poses.csv");
  const auto c = compare(poses, mimic::read_pose_csv(dir / "truth.csv"));
  EXPECT_GE(c.ok, 40u) << r.output;
  EXPECT_EQ(c.matched, c.ok);
  EXPECT_LT(c.median(), 0.5);
}

TEST(LivePipeline, TrackFakeCamerasPipelineRuns) {
  // The README's pipeline for the fake cameras, on this test's own cameras.
  const auto dir = test_dir();
  auto cams = start_cameras(dir / "truth.csv");
  const auto r = live::run(
      std::string(MIMIC_CLI) + " run " + live::kSource +
      "/pipelines/track-fake-cameras.yaml --quiet --set cameras.cameras=" + cams->id_list() +
      " --set cameras.max_frames=40 --set poses.path=" + (dir / "poses.csv").string());
  ASSERT_EQ(cams->stop(), 0) << cams->output();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto poses = mimic::read_pose_csv(dir / "poses.csv");
  ASSERT_EQ(poses.size(), 40u);
  // Its times count from the first set, so each pose is held against the nearest point of the
  // true path: a wrong pose lies off it. As in the first test, a frame set with one camera's
  // frame incomplete (a loaded machine) is tracked from the other camera's view, less exactly in
  // depth, but never grossly wrong (thesis Table 5.4: off by more than 10 mm).
  const auto truth = mimic::read_pose_csv(dir / "truth.csv");
  std::vector<double> off_mm;
  for (const auto& p : poses) {
    if (p.status != mimic::PoseStatus::ok) continue;
    double nearest = 1e9;
    for (const auto& t : truth) nearest = std::min(nearest, (p.position_mm - t.position_mm).norm());
    EXPECT_LT(nearest, 10.0) << "pose of frame " << p.frame;
    off_mm.push_back(nearest);
  }
  ASSERT_GE(off_mm.size(), 20u) << r.output;
  std::sort(off_mm.begin(), off_mm.end());
  EXPECT_LT(off_mm[off_mm.size() / 2], 0.5) << "median distance from the true path";
}

TEST(LivePipeline, CameraSmallerThanTheCalibrationIsRefused) {
  const auto dir = test_dir();
  auto cams = start_cameras(dir / "truth.csv", {"--sensor", "800x600"});
  const auto r = track(cams->address_list(), dir / "poses.csv", "--set cameras.max_frames=5");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  expect_contains(r.output, "camera '" + cams->cameras().at(0).address +
                                "' (index 0) cannot "
                                "deliver 1024x768 images: its sensor has 800x600 pixels");
  EXPECT_FALSE(std::filesystem::exists(dir / "poses.csv"));
}

TEST(LivePipeline, ImageSizeOtherThanTheCalibrationIsRefused) {
  const auto dir = test_dir();
  auto cams = start_cameras(dir / "truth.csv");
  const auto r = track(cams->address_list(), dir / "poses.csv",
                       "--set cameras.width=640 --set cameras.height=480");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  expect_contains(r.output,
                  "width x height 640x480 differs from the 1024x768 of camera 0 in the rig "
                  "calibration 'rig'");
}

TEST(LivePipeline, MissingCameraIsNamedWithWhatAravisSees) {
  const auto dir = test_dir();
  auto cams = start_cameras(dir / "truth.csv");
  const auto r = track(cams->cameras().at(0).device_id + ",Aravis-Fake-NoSuchCamera",
                       dir / "poses.csv", "--set cameras.max_frames=5");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  expect_contains(r.output, "camera 'Aravis-Fake-NoSuchCamera' not found");
  expect_contains(r.output, cams->cameras().at(1).device_id);  // in "Aravis sees: ..."
}

}  // namespace
