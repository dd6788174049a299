// Camera model against OpenCV's calib3d (an independent implementation of the same Brown model):
// cv::projectPoints for the forward model, cv::undistortPoints (tight termination) and a round
// trip through cv::projectPoints for the inverse.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>

#include "mimic/geometry/camera.hpp"

namespace {

mimic::CameraModel test_camera(const Eigen::Matrix<double, 5, 1>& dist) {
  mimic::CameraModel cam;
  cam.width = 1024;
  cam.height = 768;
  cam.K << 1400.0, 0.0, 515.3, 0.0, 1395.0, 380.7, 0.0, 0.0, 1.0;
  cam.dist = dist;
  cam.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, -1.0, 0.4).normalized()).toRotationMatrix();
  cam.t = Eigen::Vector3d(120.0, -40.0, 2900.0);
  return cam;
}

std::vector<Eigen::Matrix<double, 5, 1>> distortions() {
  std::vector<Eigen::Matrix<double, 5, 1>> d(4);
  d[0] << 0, 0, 0, 0, 0;
  d[1] << -0.21, 0.12, 0.0012, -0.0008, -0.02;  // a typical 8 mm lens
  d[2] << 0.15, -0.3, -0.002, 0.0015, 0.1;
  d[3] << -0.35, 0.2, 0.0, 0.0, -0.06;  // strong barrel
  return d;
}

// World points that land inside the image of test_camera.
std::vector<Eigen::Vector3d> world_points(const mimic::CameraModel& cam, int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-0.35, 0.35), uy(-0.27, 0.27), uz(1500.0, 4500.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double z = uz(rng);
    const Eigen::Vector3d pc(ux(rng) * z, uy(rng) * z, z);
    pts.push_back(cam.R.transpose() * (pc - cam.t));
  }
  return pts;
}

}  // namespace

TEST(Camera, ProjectMatchesOpenCV) {
  for (const auto& dist : distortions()) {
    const auto cam = test_camera(dist);
    const auto pts = world_points(cam, 500);
    std::vector<cv::Point3d> object;
    for (const auto& p : pts) object.emplace_back(p.x(), p.y(), p.z());
    cv::Mat K, D, R, rvec, tvec;
    cv::eigen2cv(cam.K, K);
    cv::eigen2cv(Eigen::Matrix<double, 1, 5>(dist.transpose()), D);
    cv::eigen2cv(cam.R, R);
    cv::Rodrigues(R, rvec);
    cv::eigen2cv(cam.t, tvec);
    std::vector<cv::Point2d> image;
    cv::projectPoints(object, rvec, tvec, K, D, image);
    for (size_t i = 0; i < pts.size(); ++i) {
      const auto px = mimic::project(cam, pts[i]);
      ASSERT_TRUE(px.has_value());
      EXPECT_NEAR(px->x(), image[i].x, 1e-6) << "point " << i;
      EXPECT_NEAR(px->y(), image[i].y, 1e-6) << "point " << i;
    }
  }
}

TEST(Camera, BehindCameraIsNotProjected) {
  const auto cam = test_camera(distortions()[1]);
  const Eigen::Vector3d behind = cam.R.transpose() * (Eigen::Vector3d(10, 10, -100) - cam.t);
  EXPECT_FALSE(mimic::project(cam, behind).has_value());
  EXPECT_FALSE(mimic::project_camera(cam, Eigen::Vector3d(1, 1, 0)).has_value());
}

TEST(Camera, ProjectionMatrixMatchesUndistortedProjection) {
  const auto cam = test_camera(distortions()[0]);
  for (const auto& p : world_points(cam, 20)) {
    const Eigen::Vector3d h = cam.projection() * p.homogeneous();
    const auto px = mimic::project(cam, p);
    EXPECT_NEAR(px->x(), h.x() / h.z(), 1e-9);
    EXPECT_NEAR(px->y(), h.y() / h.z(), 1e-9);
  }
  // The centre projects to the null space of P.
  const Eigen::Vector3d c = cam.centre_world_mm();
  EXPECT_LT((cam.projection() * c.homogeneous()).norm(), 1e-6);
}

TEST(Camera, UndistortMatchesOpenCV) {
  for (const auto& dist : distortions()) {
    const auto cam = test_camera(dist);
    cv::Mat K, D;
    cv::eigen2cv(cam.K, K);
    cv::eigen2cv(Eigen::Matrix<double, 1, 5>(dist.transpose()), D);
    std::vector<cv::Point2d> pixels, ref;
    for (int v = 0; v <= 768; v += 48)
      for (int u = 0; u <= 1024; u += 64) pixels.emplace_back(u, v);
    cv::undistortPoints(
        pixels, ref, K, D, cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-15));
    for (size_t i = 0; i < pixels.size(); ++i) {
      const Eigen::Vector2d xy = mimic::undistort_normalised(cam, {pixels[i].x, pixels[i].y});
      // 1e-7 normalised = 1.4e-4 px: OpenCV's fixed-point iteration is the looser of the two.
      EXPECT_NEAR(xy.x(), ref[i].x, 1e-7) << "pixel " << pixels[i];
      EXPECT_NEAR(xy.y(), ref[i].y, 1e-7) << "pixel " << pixels[i];
    }
  }
}

TEST(Camera, UndistortInvertsOpenCVProjection) {
  // Round trip through the independent forward model: undistort with mimic, re-distort with
  // cv::projectPoints, and land on the same pixel.
  for (const auto& dist : distortions()) {
    const auto cam = test_camera(dist);
    cv::Mat K, D;
    cv::eigen2cv(cam.K, K);
    cv::eigen2cv(Eigen::Matrix<double, 1, 5>(dist.transpose()), D);
    std::vector<cv::Point2d> pixels;
    std::vector<cv::Point3d> rays;
    for (int v = 0; v <= 768; v += 32)
      for (int u = 0; u <= 1024; u += 32) {
        pixels.emplace_back(u, v);
        const Eigen::Vector2d xy = mimic::undistort_normalised(cam, {double(u), double(v)});
        rays.emplace_back(xy.x(), xy.y(), 1.0);
      }
    std::vector<cv::Point2d> back;
    cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, back);
    for (size_t i = 0; i < pixels.size(); ++i) {
      EXPECT_NEAR(back[i].x, pixels[i].x, 1e-8) << "pixel " << pixels[i];
      EXPECT_NEAR(back[i].y, pixels[i].y, 1e-8) << "pixel " << pixels[i];
    }
  }
}

TEST(Camera, UndistortPixelAndRay) {
  const auto cam = test_camera(distortions()[1]);
  for (const auto& p : world_points(cam, 50)) {
    const auto px = mimic::project(cam, p);
    const Eigen::Vector3d ray = mimic::pixel_ray_world(cam, *px);
    const Eigen::Vector3d expected = (p - cam.centre_world_mm()).normalized();
    EXPECT_LT((ray - expected).norm(), 1e-9);
    // undistort_pixel is the distortion-free pinhole projection.
    const Eigen::Vector3d h = cam.projection() * p.homogeneous();
    const Eigen::Vector2d ideal = mimic::undistort_pixel(cam, *px);
    EXPECT_NEAR(ideal.x(), h.x() / h.z(), 1e-6);
    EXPECT_NEAR(ideal.y(), h.y() / h.z(), 1e-6);
  }
}
