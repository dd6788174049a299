// The matcher and the pose stage against ground truth: blobs are the marker's LEDs projected with
// camera.hpp's project() plus noise (synthetic_blobs), so the true pose is known exactly.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mimic/marker_pose/pose_estimator.hpp>
#include <mimic/marker_pose/synthetic_blobs.hpp>
#include <random>
#include <string>

#include "mimic/diagnostics.hpp"
#include "mimic/epipolar_matcher/epipolar_matching.hpp"
#include "mimic/harness.hpp"
#include "mimic/marker_model.hpp"
#include "mimic/packets/pose.hpp"
#include "mimic/rig_calibration.hpp"
#include "pose/pose_world.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
namespace fs = std::filesystem;

using pose_test::kMarker85;
using pose_test::kRig2;
using pose_test::kRig4;

// The rig world with the pose estimators compared here.
struct Chain : pose_test::RigWorld {
  // thesis: sphere fit, stars, Kabsch; refined: the same + reprojection refinement; model: the
  // default method, without tracking (every frame here is an unrelated pose).
  mimic::marker_pose::PoseEstimator thesis, refined, model;
  static mimic::marker_pose::PoseConfig pcfg(bool refine, const char* method = "thesis") {
    mimic::marker_pose::PoseConfig c;
    c.refine = refine;
    c.method = method;
    c.track = false;
    return c;
  }
  explicit Chain(const fs::path& rig_file)
      : RigWorld(rig_file, kMarker85),
        thesis(marker, rig.cameras, pcfg(false)),
        refined(marker, rig.cameras, pcfg(true)),
        model(marker, rig.cameras, pcfg(true, "model")) {}
};

Quaterniond random_orientation(std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  return Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
}

Vector3d random_position(std::mt19937& rng) {
  std::uniform_real_distribution<double> x(750, 1650), y(-450, 450), z(50, 350);
  return {x(rng), y(rng), z(rng)};
}

// The marker at a random pose: the blobs every camera sees of it, which LED each blob is
// (led[camera][blob]), and the matcher's candidates for them.
struct View {
  Quaterniond q;
  Vector3d x;
  std::vector<std::vector<int>> led;
  mimic::CandidateSet cands;
};
View random_view(const Chain& ch, const mimic::marker_pose::SyntheticBlobOptions& opt,
                 std::mt19937& rng) {
  View v;
  v.q = random_orientation(rng);
  v.x = random_position(rng);
  v.cands = ch.matcher.match(
      mimic::marker_pose::synthetic_blobs(ch.rig, ch.marker, v.q, v.x, opt, rng, &v.led));
  return v;
}

struct Score {
  int frames = 0, ok = 0, gross = 0;
  double max_pos = 0, max_ang = 0, sum_pos = 0, sum_ang = 0;
};

void score(Score& s, const mimic::MarkerPose& p, const Quaterniond& q, const Vector3d& x) {
  ++s.frames;
  if (p.status != mimic::PoseStatus::ok) return;
  ++s.ok;
  const double e = (p.position_mm - x).norm();
  const double a = mimic::marker_pose::orientation_error_deg(p.orientation, q);
  if (e > 10 || a > 10) ++s.gross;
  s.max_pos = std::max(s.max_pos, e);
  s.max_ang = std::max(s.max_ang, a);
  s.sum_pos += e;
  s.sum_ang += a;
}

TEST(EpipolarMatcher, EveryLedSeenTwiceBecomesACandidateAtItsPosition) {
  Chain ch(kRig2);
  std::mt19937 rng(11);
  mimic::marker_pose::SyntheticBlobOptions opt;
  opt.noise_px = 0.05;
  for (int trial = 0; trial < 30; ++trial) {
    const auto [q, x, led, cands] = random_view(ch, opt, rng);
    int both = 0;
    for (int l0 : led[0])
      for (int l1 : led[1]) both += l0 == l1;
    int found = 0;
    for (int i = 0; i < static_cast<int>(ch.marker.leds.size()); ++i) {
      const Vector3d truth = q * ch.marker.leds[i].position_mm + x;
      for (const auto& c : cands.candidates) {
        if (c.views.size() != 2) continue;
        if (led[0][c.views[0].blob] == i && led[1][c.views[1].blob] == i) {
          // 0.05 px of noise moves depth by ~0.5 mm (1 sigma) at 3 m with a 700 mm baseline.
          EXPECT_LT((c.position_mm - truth).norm(), 3.0);
          EXPECT_LT(c.residual_px, 0.5);
          EXPECT_EQ(c.colour, ch.marker.leds[i].colour);
          ++found;
        }
      }
    }
    EXPECT_EQ(found, both) << "trial " << trial;
    EXPECT_GE(cands.candidates.size(), static_cast<size_t>(both));
  }
}

TEST(EpipolarMatcher, YellowReadAsRedStillMatchesAsYellow) {
  Chain ch(kRig2);
  std::mt19937 rng(12);
  const mimic::epipolar::Matcher strict(ch.rig.cameras, {});
  int colour = -1, alt = -1;
  EXPECT_TRUE(ch.matcher.compatible(ch.yellow, ch.red, &colour, &alt));
  EXPECT_EQ(colour, ch.yellow);
  EXPECT_TRUE(ch.matcher.compatible(ch.red, ch.red, &colour, &alt));
  EXPECT_EQ(colour, ch.red);
  EXPECT_EQ(alt, ch.yellow);
  EXPECT_FALSE(strict.compatible(ch.yellow, ch.red, &colour, &alt));
  EXPECT_FALSE(ch.matcher.compatible(ch.red, ch.marker.colour_index("green"), &colour, &alt));
}

TEST(EpipolarMatcher, FourCamerasTriangulateWithEveryViewAndImproveDepth) {
  Chain ch(kRig4);
  std::mt19937 rng(13);
  mimic::marker_pose::SyntheticBlobOptions opt;
  opt.noise_px = 0.0;
  int multi = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto [q, x, led, cands] = random_view(ch, opt, rng);
    for (const auto& c : cands.candidates) {
      const int l = led[c.views[0].camera][c.views[0].blob];
      bool same = true;
      for (const auto& v : c.views) same &= led[v.camera][v.blob] == l;
      if (!same) continue;  // a ghost match of two LEDs: the pose stage's to reject
      EXPECT_LT(c.residual_px, 1e-3);
      EXPECT_LT((c.position_mm - (q * ch.marker.leds[l].position_mm + x)).norm(), 1e-3);
      multi += c.views.size() > 2;
      for (size_t v = 1; v < c.views.size(); ++v)
        EXPECT_LT(c.views[v - 1].camera, c.views[v].camera);
    }
  }
  EXPECT_GT(multi, 0);
}

void accuracy_run(const fs::path& rig, double noise_px, double crosstalk, int frames, Score* thesis,
                  Score* refined, Score* model = nullptr) {
  Chain ch(rig);
  std::mt19937 rng(21);
  mimic::marker_pose::SyntheticBlobOptions opt;
  opt.noise_px = noise_px;
  opt.crosstalk = crosstalk;
  opt.yellow = ch.yellow;
  opt.red = ch.red;
  for (int f = 0; f < frames; ++f) {
    const Quaterniond q = random_orientation(rng);
    const Vector3d x = random_position(rng);
    const auto cands =
        ch.matcher.match(mimic::marker_pose::synthetic_blobs(ch.rig, ch.marker, q, x, opt, rng));
    score(*thesis, ch.thesis.estimate(cands), q, x);
    score(*refined, ch.refined.estimate(cands), q, x);
    if (model) {
      mimic::marker_pose::PoseDebug d;
      const auto p = ch.model.estimate(cands, &d);
      score(*model, p, q, x);
      if (getenv("POSE_DEBUG")) {
        const double e = (p.position_mm - x).norm();
        if (p.status != mimic::PoseStatus::ok || e > 1.5)
          std::printf(
              "DBG %s %s e=%.2f leds=%d rms=%.2f hyp=%d ver=%d best=%.1f second=%.1f cands=%zu\n",
              p.lost_reason.c_str(), d.detail.c_str(), e, p.leds_used, p.rms_px, d.hypotheses,
              d.verified, d.best_score, d.second_score, cands.candidates.size());
      }
    }
  }
}

TEST(MarkerPose, ThesisAndRefinedPosesMatchTheTruth) {
  Score thesis, refined, model;
  accuracy_run(kRig2, 0.15, 0.0, 300, &thesis, &refined, &model);
  EXPECT_EQ(model.gross, 0);
  EXPECT_GE(model.ok, 299) << "of 300";
  EXPECT_LT(model.sum_pos / model.ok, 0.7);
  EXPECT_LT(model.sum_ang / model.ok, 0.5);
  EXPECT_EQ(thesis.gross, 0);
  EXPECT_EQ(refined.gross, 0);
  EXPECT_GE(refined.ok, 297) << "of 300";
  EXPECT_GE(thesis.ok, 270) << "of 300";
  EXPECT_LT(refined.sum_pos / refined.ok, 1.0);
  EXPECT_LT(refined.sum_ang / refined.ok, 0.5);
  EXPECT_LT(refined.max_pos, 3.0);
  EXPECT_LT(refined.max_ang, 2.0);
  // The refinement is the point of going beyond the thesis.
  EXPECT_LT(refined.sum_pos / refined.ok, thesis.sum_pos / thesis.ok);
  std::printf("thesis: ok %d/%d mean %.2f mm %.2f deg max %.2f mm %.2f deg\n", thesis.ok,
              thesis.frames, thesis.sum_pos / thesis.ok, thesis.sum_ang / thesis.ok, thesis.max_pos,
              thesis.max_ang);
  std::printf("refine: ok %d/%d mean %.2f mm %.2f deg max %.2f mm %.2f deg\n", refined.ok,
              refined.frames, refined.sum_pos / refined.ok, refined.sum_ang / refined.ok,
              refined.max_pos, refined.max_ang);
}

TEST(MarkerPose, CrosstalkGivesNoGrossErrors) {
  Score thesis, refined, model;
  accuracy_run(kRig2, 0.15, 0.5, 300, &thesis, &refined, &model);
  EXPECT_EQ(model.gross, 0);
  EXPECT_GE(model.ok, 295) << "of 300";
  EXPECT_EQ(thesis.gross, 0);
  EXPECT_EQ(refined.gross, 0);
  EXPECT_GE(refined.ok, 290) << "of 300";
}

TEST(MarkerPose, FourCameraGhostsAreResolvedAndDepthImproves) {
  // Opposite cameras give many ghost matches; the exhaustive search hits its cap and the
  // known-radius consensus must take over without a wrong pose.
  Score t2, r2, t4, r4, m2, m4;
  accuracy_run(kRig2, 0.15, 0.045, 150, &t2, &r2, &m2);
  accuracy_run(kRig4, 0.15, 0.045, 150, &t4, &r4, &m4);
  EXPECT_EQ(m4.gross, 0);
  EXPECT_GE(m4.ok, 149) << "of 150";
  EXPECT_LT(m4.sum_pos / m4.ok, m2.sum_pos / m2.ok);
  EXPECT_EQ(r4.gross, 0);
  EXPECT_EQ(t4.gross, 0);
  EXPECT_GE(r4.ok, 148) << "of 150";
  EXPECT_LT(r4.sum_pos / r4.ok, r2.sum_pos / r2.ok);
}

// ---- bad input ----

mimic::BlobSet blobs_of(const Chain& ch, std::mt19937& rng,
                        mimic::marker_pose::SyntheticBlobOptions opt = {}) {
  return mimic::marker_pose::synthetic_blobs(
      ch.rig, ch.marker, Quaterniond(Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized())),
      Vector3d(1200, 0, 200), opt, rng);
}

// Both methods on one candidate set: the pose and the debug record of each.
struct Both {
  mimic::MarkerPose thesis, model;
  mimic::marker_pose::PoseDebug thesis_dbg, model_dbg;
};
Both estimate_both(Chain& ch, const mimic::CandidateSet& cands) {
  Both b;
  b.thesis = ch.refined.estimate(cands, &b.thesis_dbg);
  b.model = ch.model.estimate(cands, &b.model_dbg);
  return b;
}

// ok and near the truth, or lost with one of the fixed reasons and a detail: never wrong.
void expect_right_or_lost(const mimic::MarkerPose& pose, const mimic::marker_pose::PoseDebug& dbg,
                          const Quaterniond& q, const Vector3d& x) {
  if (pose.status == mimic::PoseStatus::ok) {
    EXPECT_LT((pose.position_mm - x).norm(), 10.0);
    EXPECT_LT(mimic::marker_pose::orientation_error_deg(pose.orientation, q), 10.0);
  } else {
    ASSERT_TRUE(dbg.reason.has_value());
    EXPECT_EQ(pose.lost_reason, mimic::marker_pose::lost_reason_text(*dbg.reason));
    EXPECT_FALSE(dbg.detail.empty());
  }
}

const Quaterniond kBadInputQ(Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()));
const Vector3d kBadInputX(1200, 0, 200);

TEST(BadInput, FewerThanFourLedsIsLostWithAReason) {
  Chain ch(kRig2);
  std::mt19937 rng(31);
  auto blobs = blobs_of(ch, rng);
  for (auto& cam : blobs.cameras) cam.blobs.resize(std::min<size_t>(cam.blobs.size(), 3));
  const Both r = estimate_both(ch, ch.matcher.match(blobs));
  EXPECT_EQ(r.thesis.status, mimic::PoseStatus::lost);
  EXPECT_EQ(r.thesis.lost_reason, "few LEDs");
  EXPECT_NE(r.thesis_dbg.detail.find("at least 4"), std::string::npos) << r.thesis_dbg.detail;
  EXPECT_EQ(r.model.status, mimic::PoseStatus::lost);
  EXPECT_EQ(r.model.lost_reason, "few LEDs") << r.model_dbg.detail;
  blobs.cameras[0].blobs.clear();
  blobs.cameras[1].blobs.clear();
  const Both none = estimate_both(ch, ch.matcher.match(blobs));
  EXPECT_EQ(none.thesis.status, mimic::PoseStatus::lost);
  EXPECT_EQ(none.model.lost_reason, "no input");
}

TEST(BadInput, AllBlobsOneColourNeverGivesAWrongPose) {
  Chain ch(kRig2);
  std::mt19937 rng(32);
  auto blobs = blobs_of(ch, rng);
  for (auto& cam : blobs.cameras)
    for (auto& b : cam.blobs) b.colour = ch.marker.colour_index("green");
  const Both r = estimate_both(ch, ch.matcher.match(blobs));
  // Work is bounded by counts, not by time.
  EXPECT_LE(r.thesis_dbg.fits, 2 * ch.refined.config().thesis.max_fits);
  EXPECT_LE(r.model_dbg.hypotheses, ch.model.config().max_hypotheses);
  expect_right_or_lost(r.thesis, r.thesis_dbg, kBadInputQ, kBadInputX);
  expect_right_or_lost(r.model, r.model_dbg, kBadInputQ, kBadInputX);
}

TEST(BadInput, NanAndOutOfImageCentroidsAreDroppedWithAStatus) {
  Chain ch(kRig2);
  std::mt19937 rng(33);
  auto blobs = blobs_of(ch, rng);
  mimic::Blob nan_blob;
  nan_blob.u_px = NAN;
  nan_blob.colour = 0;
  mimic::Blob far_blob;
  far_blob.u_px = 1e7;
  far_blob.v_px = -5e6;
  far_blob.colour = 0;
  blobs.cameras[0].blobs.push_back(nan_blob);
  blobs.cameras[1].blobs.push_back(far_blob);
  const auto cands = ch.matcher.match(blobs);
  EXPECT_NE(cands.status.find("NaN or out-of-image"), std::string::npos) << cands.status;
  for (const auto& c : cands.candidates) EXPECT_TRUE(c.position_mm.allFinite());
  const Both r = estimate_both(ch, cands);
  EXPECT_EQ(r.thesis.status, mimic::PoseStatus::ok) << r.thesis_dbg.detail;
  EXPECT_EQ(r.model.status, mimic::PoseStatus::ok) << r.model_dbg.detail;
  // Every blob NaN: lost, with the matcher's reason carried along.
  for (auto& cam : blobs.cameras)
    for (auto& b : cam.blobs) b.v_px = NAN;
  const Both lost = estimate_both(ch, ch.matcher.match(blobs));
  EXPECT_EQ(lost.thesis.status, mimic::PoseStatus::lost);
  EXPECT_NE(lost.thesis_dbg.detail.find("NaN"), std::string::npos) << lost.thesis_dbg.detail;
  EXPECT_EQ(lost.model.lost_reason, "no input");
  EXPECT_NE(lost.model_dbg.detail.find("NaN"), std::string::npos) << lost.model_dbg.detail;
}

TEST(BadInput, TwoHundredBlobsPerImageTakeBoundedWorkAndNoWrongPose) {
  Chain ch(kRig2);
  std::mt19937 rng(34);
  std::uniform_real_distribution<double> u(0, 1023), v(0, 767);
  std::uniform_int_distribution<int> col(0, 4);
  for (int trial = 0; trial < 3; ++trial) {
    auto blobs = blobs_of(ch, rng);
    for (auto& cam : blobs.cameras)
      while (cam.blobs.size() < 200) {
        mimic::Blob b;
        b.u_px = u(rng);
        b.v_px = v(rng);
        b.colour = col(rng);
        cam.blobs.push_back(b);
      }
    const Both r = estimate_both(ch, ch.matcher.match(blobs));
    EXPECT_LE(r.thesis_dbg.fits, 2 * ch.refined.config().thesis.max_fits);
    EXPECT_LE(r.model_dbg.hypotheses, ch.model.config().max_hypotheses);
    EXPECT_LE(r.model_dbg.verified, ch.model.config().verified_hypotheses);
    expect_right_or_lost(r.thesis, r.thesis_dbg, kBadInputQ, kBadInputX);
    expect_right_or_lost(r.model, r.model_dbg, kBadInputQ, kBadInputX);
  }
}

TEST(BadInput, SingularOrMissingCameraIsAClearError) {
  Chain ch(kRig2);
  auto cams = ch.rig.cameras;
  cams[1] = cams[0];  // two cameras with one centre: no epipolar geometry
  try {
    mimic::epipolar::Matcher m(cams, {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cameras 0 and 1"), std::string::npos) << e.what();
  }
  cams[1].K.setZero();
  EXPECT_THROW(mimic::epipolar::Matcher(cams, {}), std::runtime_error);
  EXPECT_THROW(mimic::epipolar::Matcher({ch.rig.cameras[0]}, {}), std::runtime_error);
  // A blobs packet with fewer cameras than the rig.
  std::mt19937 rng(35);
  auto blobs = blobs_of(ch, rng);
  blobs.cameras.pop_back();
  try {
    ch.matcher.match(blobs);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rig calibration has 2"), std::string::npos) << e.what();
  }
  // A calibration file without camera 1.
  const fs::path bad = fs::temp_directory_path() /
                       ("mimic_pose_missing_cam_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ifstream in(kRig2);
    std::ofstream out(bad);
    std::string line;
    bool skip = false;
    while (std::getline(in, line)) {
      if (line.rfind("camera_1_", 0) == 0)
        skip = true;
      else if (!line.empty() && line[0] != ' ')
        skip = false;
      if (!skip) out << line << '\n';
    }
  }
  EXPECT_THROW(mimic::read_rig_calibration(bad), std::runtime_error);
  fs::remove(bad);
}

TEST(BadInput, LostFrameOfOneCameraIsLostWithItsStatus) {
  Chain ch(kRig2);
  std::mt19937 rng(36);
  auto blobs = blobs_of(ch, rng);
  blobs.cameras[1].ok = false;
  blobs.cameras[1].status = "file cam1/0042.png unreadable";
  const Both r = estimate_both(ch, ch.matcher.match(blobs));
  EXPECT_EQ(r.thesis.status, mimic::PoseStatus::lost);
  EXPECT_NE(r.thesis_dbg.detail.find("cam1/0042.png"), std::string::npos) << r.thesis_dbg.detail;
  // One camera: no 3D candidates, so no identification from scratch.
  EXPECT_EQ(r.model.status, mimic::PoseStatus::lost);
  EXPECT_NE(r.model_dbg.detail.find("cam1/0042.png"), std::string::npos) << r.model_dbg.detail;
}

}  // namespace

// ---- the real plugins ----

namespace harness_tests {

TEST(Plugins, MatcherPoseAndCsvThroughTheirSharedObjects) {
  Chain ch(kRig2);
  std::mt19937 rng(41);
  const Quaterniond q(Eigen::AngleAxisd(0.9, Vector3d(0.2, -1, 0.4).normalized()));
  const Vector3d x(1000, 150, 250);
  mimic::marker_pose::SyntheticBlobOptions opt;
  auto blobs = mimic::marker_pose::synthetic_blobs(ch.rig, ch.marker, q, x, opt, rng);
  blobs.frame = 7;
  blobs.t_s = 0.28;

  mimic::testing::StageHarness m("epipolar_matcher",
                                 "{threshold_px: 2.5, confusable: [yellow:red]}");
  m.resource("rig", "rig_calibration", "calibration: " + kRig2.string());
  m.resource("marker", "marker_model", "file: " + kMarker85.string());
  m.push("blobs", mimic::Packet::make(blobs, 7, 0.28));
  m.end();
  const auto cands = m.outputs<mimic::CandidateSet>("candidates");
  ASSERT_EQ(cands.size(), 1u);
  EXPECT_GE(cands[0].candidates.size(), 4u);

  // The poses marker_pose with `options` makes of the candidates, through the real .so.
  const auto poses_of = [&](const std::string& options) {
    mimic::testing::StageHarness p("marker_pose", options);
    p.resource("rig", "rig_calibration", "calibration: " + kRig2.string());
    p.resource("marker", "marker_model", "file: " + kMarker85.string());
    p.push("candidates", mimic::Packet::make(cands[0], 7, 0.28));
    p.end();
    return p.outputs<mimic::MarkerPose>("pose");
  };
  for (const char* refine :
       {"{method: thesis, refine: true}", "{method: thesis, refine: false}", "{}"}) {
    const auto poses = poses_of(refine);
    ASSERT_EQ(poses.size(), 1u);
    EXPECT_EQ(poses[0].status, mimic::PoseStatus::ok) << poses[0].lost_reason;
    EXPECT_EQ(poses[0].frame, 7);
    EXPECT_LT((poses[0].position_mm - x).norm(), 5.0) << refine;
    EXPECT_LT(mimic::marker_pose::orientation_error_deg(poses[0].orientation, q), 3.0) << refine;
    EXPECT_GE(poses[0].leds_used, 4);
  }
  // The thesis search's options are bound inside PoseConfig::thesis: validated like any
  // parameter, and the value given reaches the search (more LEDs required than the marker has
  // in view: lost for few LEDs, where the default found the pose).
  EXPECT_THROW(mimic::testing::StageHarness("marker_pose", "{min_leds: 3}"),
               mimic::ValidationError);
  {
    const auto poses = poses_of("{method: thesis, min_leds: 1000}");
    ASSERT_EQ(poses.size(), 1u);
    EXPECT_EQ(poses[0].status, mimic::PoseStatus::lost);
    EXPECT_EQ(poses[0].lost_reason, "few LEDs");
  }

  const fs::path csv =
      fs::temp_directory_path() / ("mimic_poses_" + std::to_string(::getpid()) + ".csv");
  {
    mimic::testing::StageHarness s("poses_csv", "{path: " + csv.string() + "}");
    mimic::MarkerPose ok;
    ok.frame = 3;
    ok.t_s = 0.12;
    ok.position_mm = {1.5, -2.25, 3};
    ok.orientation = Quaterniond(0.5, 0.5, -0.5, 0.5);
    ok.status = mimic::PoseStatus::ok;
    ok.leds_used = 9;
    ok.rms_px = 0.25;
    mimic::MarkerPose lost;
    lost.frame = 4;
    lost.lost_reason = "only 3 LED candidates, at least 4 needed";
    s.push("pose", mimic::Packet::make(ok, 3, 0.12));
    s.push("pose", mimic::Packet::make(lost, 4, 0.16));
    s.end();
  }
  std::ifstream in(csv);
  std::string header, row1, row2;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  EXPECT_EQ(header, "frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px");
  EXPECT_EQ(
      row1,
      "3,0.120000,1.5000,-2.2500,3.0000,0.50000000,0.50000000,-0.50000000,0.50000000,ok,9,0.2500");
  EXPECT_EQ(row2.substr(0, 2), "4,");
  EXPECT_NE(row2.find("lost: only 3 LED candidates; at least 4 needed"), std::string::npos) << row2;
  fs::remove(csv);
}

TEST(Plugins, BadConfusableEntryIsAClearError) {
  try {
    mimic::testing::StageHarness m("epipolar_matcher", "{confusable: [yellow-red]}");
    m.resource("rig", "rig_calibration", "calibration: " + kRig2.string());
    m.resource("marker", "marker_model", "file: " + kMarker85.string());
    m.push("blobs", mimic::Packet::make(mimic::BlobSet{}, 0, 0.0));
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("yellow-red"), std::string::npos) << e.what();
  }
}

}  // namespace harness_tests
