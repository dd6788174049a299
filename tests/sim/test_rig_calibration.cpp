// Rig calibration file: round trip, a file written by OpenCV's Python binding
// read by mimic (the contract with every OpenCV user), and bad files with messages naming the
// file and the key.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "mimic/rig_calibration.hpp"

namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("mimic_sim_calib_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

mimic::RigCalibration two_cameras() {
  mimic::RigCalibration rig;
  rig.image_width = 1024;
  rig.image_height = 768;
  for (int i = 0; i < 2; ++i) {
    mimic::CameraModel c;
    c.width = 1024;
    c.height = 768;
    c.K << 1720.5 + i, 0.0, 511.25, 0.0, 1719.0, 383.5 - i, 0.0, 0.0, 1.0;
    c.dist << -0.12, 0.15 + 0.01 * i, 0.0005, -0.0003, 0.001;
    c.R = Eigen::AngleAxisd(0.2 + i, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    c.t = Eigen::Vector3d(100.0 * i, -1200.25, 3000.125);
    rig.cameras.push_back(c);
  }
  return rig;
}

std::string message_of(const fs::path& file) {
  try {
    mimic::read_rig_calibration(file);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

void write_text(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

const char* kHeader = "%YAML:1.0\n---\n";

std::string mat(const std::string& name, int rows, int cols, const std::string& data) {
  return name + ": !!opencv-matrix\n   rows: " + std::to_string(rows) +
         "\n   cols: " + std::to_string(cols) + "\n   dt: d\n   data: [" + data + "]\n";
}

// Camera 0's entries with the given K and dist entries (whole matrices, of any shape).
std::string camera0_entries(const std::string& K_entry, const std::string& dist_entry,
                            const std::string& R = "1, 0, 0, 0, 1, 0, 0, 0, 1") {
  return K_entry + dist_entry + mat("camera_0_R", 3, 3, R) + mat("camera_0_t", 3, 1, "0, 0, 3000");
}

const std::string kK0 = "1700, 0, 512, 0, 1700, 384, 0, 0, 1";

std::string camera0(const std::string& K = kK0,
                    const std::string& R = "1, 0, 0, 0, 1, 0, 0, 0, 1") {
  return camera0_entries(mat("camera_0_K", 3, 3, K), mat("camera_0_dist", 1, 5, "0, 0, 0, 0, 0"),
                         R);
}

}  // namespace

TEST(RigCalibration, RoundTrip) {
  auto rig = two_cameras();
  rig.hue_classes = {{{"red", 340, 20}, {"yellow", 25, 80}}, {{"red", 345, 18}}};
  const fs::path f = temp_dir() / "round_trip.yaml";
  mimic::write_rig_calibration(rig, f);
  const auto back = mimic::read_rig_calibration(f);
  EXPECT_EQ(back.image_width, 1024);
  EXPECT_EQ(back.image_height, 768);
  ASSERT_EQ(back.cameras.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.cameras[i].width, 1024);
    EXPECT_LT((back.cameras[i].K - rig.cameras[i].K).norm(), 1e-12);
    EXPECT_LT((back.cameras[i].dist - rig.cameras[i].dist).norm(), 1e-12);
    EXPECT_LT((back.cameras[i].R - rig.cameras[i].R).norm(), 1e-12);
    EXPECT_LT((back.cameras[i].t - rig.cameras[i].t).norm(), 1e-12);
  }
  ASSERT_EQ(back.hue_classes.size(), 2u);
  ASSERT_EQ(back.hue_classes[0].size(), 2u);
  EXPECT_EQ(back.hue_classes[0][1].colour, "yellow");
  EXPECT_DOUBLE_EQ(back.hue_classes[0][0].hue_min_deg, 340);
  EXPECT_DOUBLE_EQ(back.hue_classes[1][0].hue_max_deg, 18);
  EXPECT_TRUE(back.camera_hue_classes(5).empty());
}

TEST(RigCalibration, FileWrittenByOpenCVPythonIsRead) {
  const fs::path dir = temp_dir();
  const fs::path script = dir / "write.py", f = dir / "from_cv2.yaml", check = dir / "check.txt";
  std::ofstream(script) << R"(import sys, cv2, numpy as np
from scipy.spatial.transform import Rotation
out = sys.argv[1]
fs = cv2.FileStorage(out, cv2.FILE_STORAGE_WRITE)
fs.write("image_width", 1024)
fs.write("image_height", 768)
fs.write("camera_count", 2)
for i in range(2):
    K = np.array([[1700.0 + i, 0, 510.5], [0, 1701.0, 380.25], [0, 0, 1]])
    d = np.array([[-0.1 * (i + 1), 0.05, 0.001, -0.002, 0.01]])
    R = Rotation.from_rotvec([0.1, -0.2 * (i + 1), 0.3]).as_matrix()
    t = np.array([[-350.0 + 700 * i], [1200.0], [3000.0]])
    fs.write("camera_%d_K" % i, K)
    fs.write("camera_%d_dist" % i, d)
    fs.write("camera_%d_R" % i, R)
    fs.write("camera_%d_t" % i, t)
fs.release()
# An independent projection of one world point with cv2, to compare with mimic's model.
X = np.array([[1200.0, 0.0, 200.0]])
with open(sys.argv[2], "w") as c:
    for i in range(2):
        fsr = cv2.FileStorage(out, cv2.FILE_STORAGE_READ)
        K = fsr.getNode("camera_%d_K" % i).mat(); d = fsr.getNode("camera_%d_dist" % i).mat()
        R = fsr.getNode("camera_%d_R" % i).mat(); t = fsr.getNode("camera_%d_t" % i).mat()
        px, _ = cv2.projectPoints(X, cv2.Rodrigues(R)[0], t, K, d)
        c.write("%.10f %.10f\n" % (px[0, 0, 0], px[0, 0, 1]))
)";
  const std::string cmd = std::string(MIMIC_REFERENCE_PYTHON) + " " + script.string() + " " +
                          f.string() + " " + check.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto rig = mimic::read_rig_calibration(f);
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_DOUBLE_EQ(rig.cameras[1].K(0, 0), 1701.0);
  EXPECT_DOUBLE_EQ(rig.cameras[1].dist[0], -0.2);
  EXPECT_DOUBLE_EQ(rig.cameras[1].t.x(), 350.0);
  std::ifstream in(check);
  for (size_t i = 0; i < 2; ++i) {
    double u = 0, v = 0;
    in >> u >> v;
    const auto px = mimic::project(rig.cameras[i], Eigen::Vector3d(1200.0, 0.0, 200.0));
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), u, 1e-6);
    EXPECT_NEAR(px->y(), v, 1e-6);
  }
}

TEST(RigCalibration, FileWrittenByMimicIsReadByOpenCVPython) {
  const fs::path dir = temp_dir();
  const fs::path f = dir / "for_cv2.yaml", script = dir / "read.py";
  mimic::write_rig_calibration(two_cameras(), f);
  std::ofstream(script) << R"(import sys, cv2, numpy as np
fs = cv2.FileStorage(sys.argv[1], cv2.FILE_STORAGE_READ)
assert int(fs.getNode("camera_count").real()) == 2
assert int(fs.getNode("image_width").real()) == 1024
K = fs.getNode("camera_1_K").mat()
assert K.shape == (3, 3) and abs(K[0, 0] - 1721.5) < 1e-9, K
assert fs.getNode("camera_0_dist").mat().shape == (1, 5)
t = fs.getNode("camera_1_t").mat()
assert t.shape == (3, 1) and abs(t[0, 0] - 100.0) < 1e-9
R = fs.getNode("camera_0_R").mat()
assert np.allclose(R @ R.T, np.eye(3))
)";
  const std::string cmd =
      std::string(MIMIC_REFERENCE_PYTHON) + " " + script.string() + " " + f.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(RigCalibration, BadFilesNameTheFileAndKey) {
  const fs::path dir = temp_dir();
  struct Case {
    std::string name, text, expect;
  };
  const std::string head = std::string(kHeader) + "image_width: 1024\nimage_height: 768\n";
  const std::vector<Case> cases = {
      {"missing_count.yaml", head + camera0(), "camera_count"},
      {"missing_camera.yaml", head + "camera_count: 2\n" + camera0(),
       "camera 1 is missing (no key camera_1_K)"},
      {"wrong_size.yaml",
       head + "camera_count: 1\n" +
           camera0_entries(mat("camera_0_K", 2, 3, "1700, 0, 512, 0, 1700, 384"),
                           mat("camera_0_dist", 1, 5, "0, 0, 0, 0, 0")),
       "camera_0_K is 2x3, expected 3x3"},
      {"wrong_dist.yaml",
       head + "camera_count: 1\n" +
           camera0_entries(mat("camera_0_K", 3, 3, kK0), mat("camera_0_dist", 1, 4, "0, 0, 0, 0")),
       "camera_0_dist is 1x4, expected 1x5"},
      {"singular_K.yaml", head + "camera_count: 1\n" + camera0("0, 0, 512, 0, 1700, 384, 0, 0, 1"),
       "camera_0_K is not a valid (non-singular)"},
      {"bad_R.yaml",
       head + "camera_count: 1\n" +
           camera0("1700, 0, 512, 0, 1700, 384, 0, 0, 1", "1, 0.1, 0, 0, 1, 0, 0, 0, 1"),
       "camera_0_R is not orthonormal"},
      {"reflection.yaml",
       head + "camera_count: 1\n" +
           camera0("1700, 0, 512, 0, 1700, 384, 0, 0, 1", "-1, 0, 0, 0, 1, 0, 0, 0, 1"),
       "camera_0_R is a reflection"},
      {"missing_t.yaml",
       head + "camera_count: 1\n" + mat("camera_0_K", 3, 3, "1700, 0, 512, 0, 1700, 384, 0, 0, 1") +
           mat("camera_0_dist", 1, 5, "0, 0, 0, 0, 0") +
           mat("camera_0_R", 3, 3, "1, 0, 0, 0, 1, 0, 0, 0, 1"),
       "key camera_0_t is missing"},
      {"zero_width.yaml",
       std::string(kHeader) + "image_width: 0\nimage_height: 768\ncamera_count: 1\n" + camera0(),
       "image_width is 0"},
      {"garbage.yaml", "this is : not : yaml [\n", "garbage.yaml"},
  };
  for (const auto& c : cases) {
    const fs::path f = dir / c.name;
    write_text(f, c.text);
    const std::string msg = message_of(f);
    EXPECT_NE(msg.find(f.string()), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
  }
  EXPECT_NE(message_of(dir / "does_not_exist.yaml").find("file not found"), std::string::npos);
}
