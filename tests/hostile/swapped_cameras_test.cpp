// Swapped cameras: the blobs of camera 0 handed over as camera 1's and the other way round. Every
// camera sees LEDs, but (almost) nothing matches; the epipolar_matcher stage (its real .so)
// must say so within its first frame sets, and stay silent on the same blobs in the right order.
// The blobs are projections of random points of the demonstrator's working volume through
// OpenCV's projectPoints with the shipped rig calibration (independent of mimic's camera code).
#include <gtest/gtest.h>

#include <cstdio>
#include <mimic/harness.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/packets/candidates.hpp>
#include <mimic/rig_calibration.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>
#include <string>

namespace {

const std::string kRig = std::string(MIMIC_SOURCE_DIR) + "/pipelines/rigs/demonstrator.yaml";
const std::string kMarker =
    std::string(MIMIC_SOURCE_DIR) + "/pipelines/markers/dodecahedron20.yaml";

// One frame set: 8 points seen by both cameras, as blobs of colour 0.
mimic::BlobSet blob_set(const mimic::RigCalibration& rig, std::mt19937_64& rng, int64_t frame,
                        bool swapped) {
  std::uniform_real_distribution<double> x(800, 1600), y(-400, 400), z(50, 350);
  mimic::BlobSet set;
  set.frame = frame;
  set.t_s = frame * 0.04;
  set.cameras.resize(2);
  while (set.cameras[0].blobs.size() < 8) {
    const cv::Point3d p(x(rng), y(rng), z(rng));
    std::array<mimic::Blob, 2> seen;
    bool inside = true;
    for (int c = 0; c < 2; ++c) {
      const auto& cam = rig.cameras[size_t(c)];
      cv::Mat K, R, t, dist;
      cv::eigen2cv(cam.K, K);
      cv::eigen2cv(cam.R, R);
      cv::eigen2cv(cam.t, t);
      cv::eigen2cv(cam.dist, dist);
      cv::Mat rvec;
      cv::Rodrigues(R, rvec);
      std::vector<cv::Point2d> px;
      cv::projectPoints(std::vector<cv::Point3d>{p}, rvec, t, K, dist, px);
      inside = inside && px[0].x > 5 && px[0].y > 5 && px[0].x < rig.image_width - 5 &&
               px[0].y < rig.image_height - 5;
      seen[size_t(c)].u_px = px[0].x;
      seen[size_t(c)].v_px = px[0].y;
      seen[size_t(c)].area_px = 12;
      seen[size_t(c)].peak = 200;
      seen[size_t(c)].intensity = 1800;
      seen[size_t(c)].colour = 0;
    }
    if (!inside) continue;
    for (int c = 0; c < 2; ++c) set.cameras[size_t(c)].blobs.push_back(seen[size_t(c)]);
  }
  if (swapped) std::swap(set.cameras[0], set.cameras[1]);
  return set;
}

struct Outcome {
  std::vector<std::string> warnings;
  size_t candidates = 0, sets_with_status = 0;
};

Outcome match(bool swapped) {
  mimic::testing::StageHarness h("epipolar_matcher");
  h.resource("rig", "rig_calibration", "{calibration: " + kRig + "}");
  h.resource("marker", "marker_model", "{file: " + kMarker + "}");
  const auto rig = mimic::read_rig_calibration(kRig);
  std::mt19937_64 rng(4242);
  for (int64_t f = 0; f < 40; ++f)
    h.push("blobs", mimic::Packet::make(blob_set(rig, rng, f, swapped), f, f * 0.04));
  h.end();
  Outcome o;
  o.warnings = h.warnings();
  for (const auto& c : h.outputs<mimic::CandidateSet>("candidates")) {
    o.candidates += c.candidates.size();
    o.sets_with_status += c.status.find("swapped") != std::string::npos;
  }
  return o;
}

TEST(SwappedCameras, AreNamedWithinTheFirstFrameSets) {
  const Outcome right = match(false);
  EXPECT_GT(right.candidates, 40u * 8 / 2) << "the reference order must match";
  for (const auto& w : right.warnings) EXPECT_EQ(w.find("swapped"), std::string::npos) << w;
  EXPECT_EQ(right.sets_with_status, 0u);

  const Outcome swapped = match(true);
  std::printf(
      "40 frame sets of 8 LEDs: %zu candidates in the calibration's camera order, %zu "
      "with the cameras swapped\n",
      right.candidates, swapped.candidates);
  EXPECT_LT(swapped.candidates, 40u * 8 / 4);
  ASSERT_FALSE(swapped.warnings.empty());
  bool named = false;
  for (const auto& w : swapped.warnings)
    named = named || (w.find("the first 25 frame sets with LEDs in every camera gave") !=
                          std::string::npos &&
                      w.find("swapped") != std::string::npos);
  EXPECT_TRUE(named) << swapped.warnings.front();
  EXPECT_GE(swapped.sets_with_status, 10u);
}

}  // namespace
