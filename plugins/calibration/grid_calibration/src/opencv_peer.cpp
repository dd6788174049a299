// cv::calibrateCamera as a peer. See opencv_peer.hpp.
#include "mimic/grid_calibration/opencv_peer.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace mimic::grid_calibration {

OpenCvCalibration calibrate_camera_opencv(const CameraModel& start,
                                          std::span<const Eigen::Vector3d> world_mm,
                                          std::span<const Eigen::Vector2d> pixels) {
  OpenCvCalibration r;
  std::vector<std::vector<cv::Point3f>> object(1);
  std::vector<std::vector<cv::Point2f>> image(1);
  for (size_t i = 0; i < world_mm.size() && i < pixels.size(); ++i) {
    object[0].emplace_back(static_cast<float>(world_mm[i](0)), static_cast<float>(world_mm[i](1)),
                           static_cast<float>(world_mm[i](2)));
    image[0].emplace_back(static_cast<float>(pixels[i](0)), static_cast<float>(pixels[i](1)));
  }
  cv::Mat K(3, 3, CV_64F), dist = cv::Mat::zeros(1, 5, CV_64F);
  Eigen::Matrix3d k0 = start.K;
  k0(0, 1) = 0.0;  // OpenCV's model has no skew
  cv::eigen2cv(k0, K);
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    r.rms_px = cv::calibrateCamera(
        object, image, cv::Size(start.width, start.height), K, dist, rvecs, tvecs,
        cv::CALIB_USE_INTRINSIC_GUESS,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12));
  } catch (const cv::Exception&) {
    return r;
  }
  cv::Mat Rm;
  cv::Rodrigues(rvecs[0], Rm);
  r.camera = start;
  cv::cv2eigen(K, r.camera.K);
  for (int i = 0; i < 5; ++i) r.camera.dist(i) = dist.at<double>(0, i);
  cv::cv2eigen(Rm, r.camera.R);
  for (int i = 0; i < 3; ++i) r.camera.t(i) = tvecs[0].at<double>(i);
  r.ok = r.camera.K.allFinite() && r.camera.dist.allFinite();
  return r;
}

}  // namespace mimic::grid_calibration
