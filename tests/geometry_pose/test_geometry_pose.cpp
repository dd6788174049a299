// Core geometry of the pose chain, each function against an independent reference: a closed form,
// or numpy / scipy / cv2 run through MIMIC_REFERENCE_PYTHON (Debian's python3).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mimic/geometry/camera.hpp"
#include "mimic/geometry/epipolar.hpp"
#include "mimic/geometry/kabsch.hpp"
#include "mimic/geometry/sphere_fit.hpp"
#include "mimic/geometry/triangulation.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using mimic::Matrix34d;

// Runs `script` with the reference python; `input` goes to a file whose path is argv[1]; returns
// whitespace-separated numbers printed by the script.
std::vector<double> run_python(const std::string& script, const std::string& input) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("mimic_geom_" + std::to_string(::getpid()) + "_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  const auto py = dir / "ref.py", in = dir / "in.txt";
  std::ofstream(py) << script;
  std::ofstream(in) << input;
  const std::string cmd =
      std::string(MIMIC_REFERENCE_PYTHON) + " " + py.string() + " " + in.string() + " 2>&1";
  FILE* f = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (f && fgets(buf, sizeof buf, f)) out += buf;
  const int rc = f ? pclose(f) : -1;
  std::filesystem::remove_all(dir);
  EXPECT_EQ(rc, 0) << out;
  std::istringstream is(out);
  std::vector<double> v;
  double x;
  while (is >> x) v.push_back(x);
  return v;
}

mimic::CameraModel make_camera(const Vector3d& centre, const Vector3d& look_at, double f = 1200) {
  mimic::CameraModel c;
  c.width = 1280;
  c.height = 1024;
  c.K << f, 0, 640, 0, f * 1.01, 512, 0, 0, 1;
  const Vector3d z = (look_at - centre).normalized();
  const Vector3d x = Vector3d::UnitZ().cross(z).normalized();
  const Vector3d y = z.cross(x);
  c.R.row(0) = x;
  c.R.row(1) = y;
  c.R.row(2) = z;
  c.t = -c.R * centre;
  return c;
}

Vector2d pinhole(const Matrix34d& P, const Vector3d& X) {
  return (P * X.homogeneous()).hnormalized();
}

Matrix3d skew(const Vector3d& a) {
  Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

TEST(Epipolar, FundamentalMatchesClosedFormOfCalibratedPair) {
  const auto c1 = make_camera({-400, -1500, 300}, {0, 0, 0});
  const auto c2 = make_camera({450, -1450, 350}, {0, 50, 0}, 1100);
  const Matrix3d F = mimic::fundamental_from_projections(c1.projection(), c2.projection());
  // Independent closed form: F = K2^-T [t]x R K1^-1 with (R, t) = camera 2 from camera 1.
  const Matrix3d R = c2.R * c1.R.transpose();
  const Vector3d t = c2.t - R * c1.t;
  Matrix3d Fref = c2.K.inverse().transpose() * skew(t) * R * c1.K.inverse();
  Fref /= Fref.norm();
  const double sign = (F.array() * Fref.array()).sum() > 0 ? 1.0 : -1.0;
  EXPECT_LT((F - sign * Fref).norm(), 1e-9);
  EXPECT_NEAR(F.norm(), 1.0, 1e-12);
  EXPECT_LT(std::abs(F.determinant()), 1e-12);
  // And the epipolar constraint (eq. 3.17) on projected points.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-300, 300);
  for (int i = 0; i < 20; ++i) {
    const Vector3d X(u(rng), u(rng), u(rng));
    const Vector2d p1 = pinhole(c1.projection(), X), p2 = pinhole(c2.projection(), X);
    EXPECT_LT(mimic::epipolar_distance_px(F, p1, p2), 1e-6);
    EXPECT_LT(mimic::symmetric_epipolar_distance_px(F, p1, p2), 1e-6);
  }
}

TEST(Epipolar, DistanceIsPerpendicularPixelOffset) {
  const auto c1 = make_camera({-400, -1500, 300}, {0, 0, 0});
  const auto c2 = make_camera({450, -1450, 350}, {0, 50, 0});
  const Matrix3d F = mimic::fundamental_from_projections(c1.projection(), c2.projection());
  const Vector3d X(20, -30, 40);
  const Vector2d p1 = pinhole(c1.projection(), X), p2 = pinhole(c2.projection(), X);
  const Vector3d l = mimic::epipolar_line(F, p1);
  EXPECT_NEAR(l.head<2>().norm(), 1.0, 1e-12);
  const Vector2d normal = l.head<2>();
  const Vector2d along(-normal.y(), normal.x());
  // Moving along the line keeps the distance zero; moving along the normal by 3.5 px gives 3.5.
  EXPECT_LT(mimic::epipolar_distance_px(F, p1, p2 + 40.0 * along), 1e-6);
  EXPECT_NEAR(mimic::epipolar_distance_px(F, p1, p2 + 3.5 * normal), 3.5, 1e-6);
}

TEST(Epipolar, RankDeficientProjectionThrows) {
  Matrix34d P = Matrix34d::Zero();
  P(0, 0) = 1;
  EXPECT_THROW(mimic::fundamental_from_projections(P, P), std::invalid_argument);
  const auto c1 = make_camera({-400, -1500, 300}, {0, 0, 0});
  EXPECT_THROW(mimic::fundamental_from_projections(c1.projection(), c1.projection()),
               std::invalid_argument);
}

TEST(Triangulation, TwoViewsMatchOpenCvAndNumpySvd) {
  const auto c1 = make_camera({-400, -1500, 300}, {0, 0, 0});
  const auto c2 = make_camera({450, -1450, 350}, {0, 50, 0});
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-300, 300);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::ostringstream in;
  in.precision(17);
  std::vector<Vector3d> exact, noisy;
  auto print = [&](const Matrix34d& P) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) in << P(r, c) << ' ';
      in << '\n';
    }
  };
  print(c1.projection());
  print(c2.projection());
  const int n = 20;
  const Matrix34d Ps[2] = {c1.projection(), c2.projection()};
  // Rows 0..n-1: exact pixels; rows n..2n-1: the same with 0.5 px noise.
  std::vector<std::array<Vector2d, 2>> sets;
  for (int i = 0; i < n; ++i) {
    const Vector3d X(u(rng), u(rng), u(rng));
    sets.push_back({pinhole(Ps[0], X), pinhole(Ps[1], X)});
  }
  for (int i = 0; i < n; ++i) {
    auto s = sets[i];
    for (auto& p : s) p += Vector2d(noise(rng), noise(rng));
    sets.push_back(s);
  }
  for (const auto& s : sets) {
    in << s[0].x() << ' ' << s[0].y() << ' ' << s[1].x() << ' ' << s[1].y() << '\n';
    const auto t = mimic::triangulate_dlt(Ps, s);
    ASSERT_TRUE(t.ok);
    (exact.size() < static_cast<size_t>(n) ? exact : noisy).push_back(t.point);
  }
  // Exact pixels: cv2.triangulatePoints. Noisy pixels: the row-normalised DLT (each row of
  // u P3 - P1, v P3 - P2 scaled to unit norm) solved with numpy's SVD; cv2 leaves the rows
  // unscaled, which in pixel units weights the views unevenly and moves noisy points by mm.
  const auto ref = run_python(R"(
import sys, numpy as np, cv2
d = np.loadtxt(sys.argv[1])
P1 = d[0:3]; P2 = d[3:6]; p = d[6:]; n = len(p) // 2
X = cv2.triangulatePoints(P1, P2, p[:n, 0:2].T.copy(), p[:n, 2:4].T.copy())
for x in (X[:3] / X[3]).T: print(*x)
for q in p[n:]:
    rows = []
    for P, (u, v) in ((P1, q[0:2]), (P2, q[2:4])):
        for r in (u * P[2] - P[0], v * P[2] - P[1]): rows.append(r / np.linalg.norm(r))
    x = np.linalg.svd(np.array(rows))[2][-1]
    print(*(x[:3] / x[3]))
)",
                              in.str());
  ASSERT_EQ(ref.size(), 6u * n);
  for (int i = 0; i < 2 * n; ++i) {
    const Vector3d r(ref[3 * i], ref[3 * i + 1], ref[3 * i + 2]);
    const Vector3d& o = i < n ? exact[i] : noisy[i - n];
    EXPECT_LT((o - r).norm(), 1e-6) << "point " << i;
  }
}

TEST(Triangulation, LinearMatchesNumpyLstsqOnNormalisedCoordinates) {
  std::vector<mimic::CameraModel> cams = {make_camera({-350, 3000, 1200}, {1200, 0, 200}),
                                          make_camera({350, 3000, 1200}, {1200, 0, 200}),
                                          make_camera({1200, -3000, 1200}, {1200, 0, 200})};
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 1e-4);  // normalised units: ~0.1 px
  std::ostringstream in;
  in.precision(17);
  std::vector<Matrix34d> P;
  for (const auto& c : cams) {
    Matrix34d Rt;
    Rt << c.R, c.t;
    P.push_back(Rt);
    for (int r = 0; r < 3; ++r) in << Rt.row(r) << '\n';
  }
  const Vector3d X(1250, -40, 260);
  std::vector<Vector2d> x;
  for (const auto& p : P) {
    x.push_back(pinhole(p, X) + Vector2d(noise(rng), noise(rng)));
    in << x.back().transpose() << " 0 0\n";
  }
  const auto ours = mimic::triangulate_linear(P, x);
  ASSERT_TRUE(ours.ok);
  const auto ref = run_python(R"(
import sys, numpy as np
d = np.loadtxt(sys.argv[1]); n = len(d) // 4
P = [d[3 * i:3 * i + 3] for i in range(n)]; x = d[3 * n:, :2]
A = []; b = []
for Pi, (u, v) in zip(P, x):
    for r in (u * Pi[2] - Pi[0], v * Pi[2] - Pi[1]):
        s = np.linalg.norm(r[:3]); A.append(r[:3] / s); b.append(-r[3] / s)
print(*np.linalg.lstsq(np.array(A), np.array(b), rcond=None)[0])
)",
                              in.str());
  ASSERT_EQ(ref.size(), 3u);
  EXPECT_LT((ours.point - Vector3d(ref[0], ref[1], ref[2])).norm(), 1e-6);
  EXPECT_LT((ours.point - X).norm(), 2.0);
}

TEST(Triangulation, NViewsExactAndDistortedCameras) {
  std::vector<mimic::CameraModel> cams = {
      make_camera({-400, -1500, 300}, {0, 0, 0}), make_camera({450, -1450, 350}, {0, 50, 0}),
      make_camera({400, 1500, 300}, {0, 0, 0}), make_camera({-450, 1450, 350}, {0, 50, 0})};
  for (auto& c : cams) c.dist << -0.2, 0.08, 0.001, -0.0015, 0.0;
  const Vector3d X(33.3, -71.2, 15.9);
  for (size_t n = 2; n <= 4; ++n) {
    std::vector<const mimic::CameraModel*> cp;
    std::vector<Vector2d> px;
    for (size_t i = 0; i < n; ++i) {
      cp.push_back(&cams[i]);
      auto p = mimic::project(cams[i], X);
      ASSERT_TRUE(p);
      px.push_back(*p);
    }
    const auto t = mimic::triangulate(cp, px);
    ASSERT_TRUE(t.ok);
    EXPECT_LT((t.point - X).norm(), 1e-6) << n << " views";
    EXPECT_LT(mimic::reprojection_rms_px(cp, px, t.point), 1e-6);
    // A 2 px shift in one view shows in the residual.
    px[0].x() += 2.0;
    EXPECT_GT(mimic::reprojection_rms_px(cp, px, X), 0.5);
  }
}

TEST(Triangulation, DegenerateInputIsNotOk) {
  const auto c1 = make_camera({-400, -1500, 300}, {0, 0, 0});
  const Matrix34d one[1] = {c1.projection()};
  const Vector2d p1[1] = {Vector2d(600, 500)};
  EXPECT_FALSE(mimic::triangulate_dlt(one, p1).ok);
  const Matrix34d same[2] = {c1.projection(), c1.projection()};
  const Vector2d ps[2] = {Vector2d(600, 500), Vector2d(600, 500)};
  EXPECT_FALSE(mimic::triangulate_dlt(same, ps).ok);
  const Vector2d nan[2] = {Vector2d(NAN, 500), Vector2d(600, 500)};
  const auto c2 = make_camera({450, -1450, 350}, {0, 50, 0});
  const Matrix34d two[2] = {c1.projection(), c2.projection()};
  EXPECT_FALSE(mimic::triangulate_dlt(two, nan).ok);
}

TEST(SphereFit, ExactPointsGiveTheSphere) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  const Vector3d c(812.5, -240.0, 1310.0);
  const double r = 50.0;
  std::vector<Vector3d> pts;
  for (int i = 0; i < 7; ++i) {
    Vector3d d(g(rng), g(rng), std::abs(g(rng)));  // one hemisphere, as a stereo pair sees it
    pts.push_back(c + r * d.normalized());
  }
  const auto f = mimic::fit_sphere_algebraic(pts);
  ASSERT_TRUE(f.ok);
  EXPECT_LT((f.centre_mm - c).norm(), 1e-8);
  EXPECT_NEAR(f.radius_mm, r, 1e-8);
  EXPECT_LT(f.shell_max_mm, 1e-8);
}

TEST(SphereFit, NoisyPointsMatchNumpyLstsqOfEq48) {
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1);
  std::ostringstream in;
  in.precision(17);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 12; ++i) {
    Vector3d d(g(rng), g(rng), g(rng));
    pts.push_back(Vector3d(100, 200, 900) + 40.0 * d.normalized() +
                  Vector3d(g(rng), g(rng), g(rng)) * 0.8);
    in << pts.back().transpose() << '\n';
  }
  const auto f = mimic::fit_sphere_algebraic(pts);
  ASSERT_TRUE(f.ok);
  const auto ref = run_python(R"(
import sys, numpy as np
p = np.loadtxt(sys.argv[1])
A = np.hstack([np.ones((len(p), 1)), 2 * p])
b = (p ** 2).sum(1)
th = np.linalg.lstsq(A, b, rcond=None)[0]
c = th[1:]; r = np.sqrt(th[0] + c @ c)
print(*c, r)
)",
                              in.str());
  ASSERT_EQ(ref.size(), 4u);
  EXPECT_LT((f.centre_mm - Vector3d(ref[0], ref[1], ref[2])).norm(), 1e-6);
  EXPECT_NEAR(f.radius_mm, ref[3], 1e-6);
}

TEST(SphereFit, CoplanarOrTooFewPointsAreNotOk) {
  std::vector<Vector3d> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_FALSE(mimic::fit_sphere_algebraic(three).ok);
  std::vector<Vector3d> planar = {{0, 0, 5}, {10, 0, 5}, {0, 10, 5}, {10, 10, 5}, {3, 7, 5}};
  EXPECT_FALSE(mimic::fit_sphere_algebraic(planar).ok);
  std::vector<Vector3d> nan = {{0, 0, 5}, {10, 0, 5}, {0, 10, 5}, {NAN, 10, 5}};
  EXPECT_FALSE(mimic::fit_sphere_algebraic(nan).ok);
}

TEST(Kabsch, MatchesScipyAlignVectorsAndRecoversExactRotation) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  const Matrix3d R =
      Eigen::AngleAxisd(1.1, Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Vector3d t(500, -20, 1200);
  std::vector<Vector3d> P, Q, Qn;
  std::ostringstream in;
  in.precision(17);
  for (int i = 0; i < 9; ++i) {
    P.push_back(50.0 * Vector3d(g(rng), g(rng), g(rng)).normalized());
    Q.push_back(R * P.back() + t);
    Qn.push_back(Q.back() + 0.7 * Vector3d(g(rng), g(rng), g(rng)));
    in << P.back().transpose() << ' ' << Qn.back().transpose() << '\n';
  }
  const auto exact = mimic::kabsch(P, Q);
  ASSERT_TRUE(exact.ok);
  EXPECT_LT((exact.R - R).norm(), 1e-10);
  EXPECT_LT((exact.t - t).norm(), 1e-8);
  const auto noisy = mimic::kabsch(P, Qn);
  ASSERT_TRUE(noisy.ok);
  const auto ref = run_python(R"(
import sys, numpy as np
from scipy.spatial.transform import Rotation
d = np.loadtxt(sys.argv[1]); p = d[:, :3]; q = d[:, 3:]
r, _ = Rotation.align_vectors(q - q.mean(0), p - p.mean(0))
print(*r.as_matrix().ravel())
)",
                              in.str());
  ASSERT_EQ(ref.size(), 9u);
  Matrix3d Rref;
  for (int i = 0; i < 9; ++i) Rref(i / 3, i % 3) = ref[i];
  EXPECT_LT((noisy.R - Rref).norm(), 1e-8);
}

TEST(Kabsch, ReflectionGuardGivesAProperRotation) {
  // Mirrored target set: the unguarded SVD solution would be a reflection (det -1).
  std::vector<Vector3d> P = {{1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {1, 1, 1}};
  std::vector<Vector3d> Q;
  for (const auto& p : P) Q.push_back(Vector3d(-p.x(), p.y(), p.z()));
  const auto f = mimic::kabsch(P, Q);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.R.determinant(), 1.0, 1e-12);
  EXPECT_LT((f.R * f.R.transpose() - Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_GT(f.rms, 0.1);  // a mirror cannot be fitted by a rotation
  std::vector<Vector3d> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  EXPECT_FALSE(mimic::kabsch(line, line).ok);
}

}  // namespace
