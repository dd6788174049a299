// Rig calibration file: OpenCV cv::FileStorage YAML so that any OpenCV user can
// read and write it. See rig_calibration.hpp for the keys.
#include "mimic/rig_calibration.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <opencv2/core.hpp>
#include <sstream>

#include "builtin_resources.hpp"

namespace mimic {

namespace {

std::string key(size_t i, const char* what) { return "camera_" + std::to_string(i) + "_" + what; }

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw std::runtime_error("rig calibration " + file.string() + ": " + what);
}

std::string shape(const cv::Mat& m) {
  return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

// Reads a numeric matrix of the given size; `alt_rows/alt_cols` is an accepted transposed shape.
cv::Mat read_matrix(const cv::FileStorage& fs, const std::filesystem::path& file,
                    const std::string& name, int rows, int cols, bool allow_transposed) {
  const cv::FileNode node = fs[name];
  if (node.empty() || node.isNone()) fail(file, "key " + name + " is missing");
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    fail(file, "key " + name + " is not a matrix (" + e.msg + ")");
  }
  if (m.empty())
    fail(file, "key " + name + " is not a matrix (expected " + std::to_string(rows) + "x" +
                   std::to_string(cols) + ")");
  if (m.channels() != 1)
    fail(file, "key " + name + " has " + std::to_string(m.channels()) + " channels, expected 1");
  if (allow_transposed && m.rows == cols && m.cols == rows) m = m.t();
  if (m.rows != rows || m.cols != cols)
    fail(file, "key " + name + " is " + shape(m) + ", expected " + std::to_string(rows) + "x" +
                   std::to_string(cols));
  cv::Mat d;
  m.convertTo(d, CV_64F);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (!std::isfinite(d.at<double>(r, c)))
        fail(file, "key " + name + " has a non-finite element at (" + std::to_string(r) + ", " +
                       std::to_string(c) + ")");
  return d;
}

int read_positive_int(const cv::FileStorage& fs, const std::filesystem::path& file,
                      const std::string& name) {
  const cv::FileNode node = fs[name];
  if (node.empty() || node.isNone()) fail(file, "key " + name + " is missing");
  if (!node.isInt()) fail(file, "key " + name + " is not an integer");
  const int v = static_cast<int>(node);
  if (v <= 0) fail(file, "key " + name + " is " + std::to_string(v) + ", expected > 0");
  return v;
}

template <int R, int C>
Eigen::Matrix<double, R, C> to_eigen(const cv::Mat& m) {
  Eigen::Matrix<double, R, C> e;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) e(r, c) = m.at<double>(r, c);
  return e;
}

template <typename Derived>
cv::Mat to_cv(const Eigen::MatrixBase<Derived>& e) {
  cv::Mat m(static_cast<int>(e.rows()), static_cast<int>(e.cols()), CV_64F);
  for (int r = 0; r < e.rows(); ++r)
    for (int c = 0; c < e.cols(); ++c) m.at<double>(r, c) = e(r, c);
  return m;
}

}  // namespace

const std::vector<HueClass>& RigCalibration::camera_hue_classes(size_t i) const {
  static const std::vector<HueClass> none;
  return i < hue_classes.size() ? hue_classes[i] : none;
}

void validate_rig_calibration(const RigCalibration& rig, const std::string& where) {
  auto bad = [&](const std::string& what) { throw std::runtime_error(where + ": " + what); };
  if (rig.image_width <= 0 || rig.image_height <= 0)
    bad("image size " + std::to_string(rig.image_width) + "x" + std::to_string(rig.image_height) +
        " is not positive");
  if (rig.cameras.empty()) bad("camera_count is 0");
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const CameraModel& c = rig.cameras[i];
    const Eigen::Matrix3d& K = c.K;
    // eq. 3.15: the last row is (0 0 1), the diagonal (focal lengths) positive and non-zero.
    if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0) || std::abs(K(1, 0)) > 1e-12 ||
        std::abs(K(2, 0)) > 1e-12 || std::abs(K(2, 1)) > 1e-12 || std::abs(K(2, 2) - 1.0) > 1e-9 ||
        !K.allFinite()) {
      std::ostringstream s;
      s << key(i, "K")
        << " is not a valid (non-singular) intrinsic matrix [fx s cx; 0 fy cy; 0 0 1]: "
        << K.format(Eigen::IOFormat(6, Eigen::DontAlignCols, ", ", "; ", "", "", "[", "]"));
      bad(s.str());
    }
    if (!c.dist.allFinite()) bad(key(i, "dist") + " has a non-finite coefficient");
    const double ortho =
        (c.R * c.R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!c.R.allFinite() || ortho > 1e-6)
      bad(key(i, "R") + " is not orthonormal (max |R R^T - I| = " + std::to_string(ortho) + ")");
    if (c.R.determinant() < 0.0) bad(key(i, "R") + " is a reflection (det R = -1), not a rotation");
    if (!c.t.allFinite()) bad(key(i, "t") + " has a non-finite element");
  }
  if (!rig.hue_classes.empty() && rig.hue_classes.size() != rig.cameras.size())
    bad("hue classes are given for " + std::to_string(rig.hue_classes.size()) +
        " cameras, but there are " + std::to_string(rig.cameras.size()));
  for (size_t i = 0; i < rig.hue_classes.size(); ++i)
    for (const auto& h : rig.hue_classes[i]) {
      if (h.colour.empty()) bad(key(i, "hue_classes") + " has a class without a colour name");
      if (!std::isfinite(h.hue_min_deg) || !std::isfinite(h.hue_max_deg) ||
          h.hue_min_deg < -360.0 || h.hue_min_deg > 360.0 || h.hue_max_deg < -360.0 ||
          h.hue_max_deg > 360.0)
        bad(key(i, "hue_classes") + " class " + h.colour +
            " has hue limits outside [-360, 360] deg");
    }
}

RigCalibration read_rig_calibration(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) fail(file, "file not found");
  cv::FileStorage fs;
  try {
    if (!fs.open(file.string(), cv::FileStorage::READ))
      fail(file, "cannot be opened as OpenCV YAML");
  } catch (const cv::Exception& e) {
    fail(file, "is not a valid OpenCV FileStorage file (" + e.msg + ")");
  }
  RigCalibration rig;
  rig.image_width = read_positive_int(fs, file, "image_width");
  rig.image_height = read_positive_int(fs, file, "image_height");
  const int count = read_positive_int(fs, file, "camera_count");
  if (count > 64) fail(file, "camera_count is " + std::to_string(count) + ", expected at most 64");
  bool any_hue = false;
  std::vector<std::vector<HueClass>> hue(static_cast<size_t>(count));
  for (size_t i = 0; i < static_cast<size_t>(count); ++i) {
    if (fs[key(i, "K")].empty())
      fail(file, "camera_count is " + std::to_string(count) + " but camera " + std::to_string(i) +
                     " is missing (no key " + key(i, "K") + ")");
    CameraModel c;
    c.width = rig.image_width;
    c.height = rig.image_height;
    c.K = to_eigen<3, 3>(read_matrix(fs, file, key(i, "K"), 3, 3, false));
    c.dist = to_eigen<1, 5>(read_matrix(fs, file, key(i, "dist"), 1, 5, true)).transpose();
    c.R = to_eigen<3, 3>(read_matrix(fs, file, key(i, "R"), 3, 3, false));
    c.t = to_eigen<3, 1>(read_matrix(fs, file, key(i, "t"), 3, 1, true));
    rig.cameras.push_back(c);
    const cv::FileNode classes = fs[key(i, "hue_classes")];
    if (!classes.empty() && !classes.isNone()) {
      if (!classes.isSeq()) fail(file, "key " + key(i, "hue_classes") + " is not a sequence");
      any_hue = true;
      int n = 0;
      for (const auto& item : classes) {
        const std::string where = "key " + key(i, "hue_classes") + " item " + std::to_string(n++);
        if (!item.isMap()) fail(file, where + " is not a map {colour, min_deg, max_deg}");
        HueClass h;
        if (!item["colour"].isString()) fail(file, where + " has no string 'colour'");
        h.colour = static_cast<std::string>(item["colour"]);
        if (!item["min_deg"].isReal() && !item["min_deg"].isInt())
          fail(file, where + " (" + h.colour + ") has no number 'min_deg'");
        if (!item["max_deg"].isReal() && !item["max_deg"].isInt())
          fail(file, where + " (" + h.colour + ") has no number 'max_deg'");
        h.hue_min_deg = static_cast<double>(item["min_deg"]);
        h.hue_max_deg = static_cast<double>(item["max_deg"]);
        hue[i].push_back(h);
      }
    }
  }
  if (any_hue) rig.hue_classes = std::move(hue);
  validate_rig_calibration(rig, "rig calibration " + file.string());
  return rig;
}

void write_rig_calibration(const RigCalibration& rig, const std::filesystem::path& file) {
  validate_rig_calibration(rig, "rig calibration to write to " + file.string());
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(file.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML))
      fail(file, "cannot be opened for writing");
    fs << "image_width" << rig.image_width;
    fs << "image_height" << rig.image_height;
    fs << "camera_count" << static_cast<int>(rig.cameras.size());
    for (size_t i = 0; i < rig.cameras.size(); ++i) {
      const CameraModel& c = rig.cameras[i];
      fs << key(i, "K") << to_cv(c.K);
      fs << key(i, "dist") << to_cv(Eigen::Matrix<double, 1, 5>(c.dist.transpose()));
      fs << key(i, "R") << to_cv(c.R);
      fs << key(i, "t") << to_cv(c.t);
      if (i < rig.hue_classes.size() && !rig.hue_classes[i].empty()) {
        fs << key(i, "hue_classes") << "[";
        for (const auto& h : rig.hue_classes[i])
          fs << "{"
             << "colour" << h.colour << "min_deg" << h.hue_min_deg << "max_deg" << h.hue_max_deg
             << "}";
        fs << "]";
      }
    }
    fs.release();
  } catch (const cv::Exception& e) {
    fail(file, "writing failed (" + e.msg + ")");
  }
}

void register_rig_calibration_resource(Registrar& registrar) {
  ResourceFactory f;
  f.spec.kind(std::string(ResourceTraits<RigCalibration>::kind))
      .doc(
          "camera intrinsics, distortion and poses in the robot base frame (OpenCV FileStorage "
          "YAML)");
  f.spec.required("calibration", ParamType::path)
      .doc("the calibration file: image_width, image_height, camera_count, camera_<i>_K/dist/R/t");
  f.load = [](const Params& p) -> std::shared_ptr<const void> {
    return std::make_shared<const RigCalibration>(read_rig_calibration(p.string("calibration")));
  };
  registrar.add_resource(std::move(f));
}

}  // namespace mimic
