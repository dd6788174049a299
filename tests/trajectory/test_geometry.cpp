// Core geometry (B-splines, quaternion interpolation) against independent references:
// scipy.interpolate.BSpline and scipy.spatial.transform.Slerp, numpy's SVD, and closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mimic/geometry/bspline.hpp"
#include "mimic/geometry/line_fit.hpp"
#include "mimic/geometry/quaternion_interp.hpp"
#include "mimic/geometry/rotation.hpp"
#include "mimic/geometry/squad_samples.hpp"
#include "trajectory/reference_python.hpp"

using namespace mimic;
using testref::list;
using testref::run_python;

namespace {
std::vector<Eigen::Vector3d> noisy_curve(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1.0);
  std::vector<Eigen::Vector3d> p;
  for (size_t i = 0; i < n; ++i) {
    const double t = 0.1 * double(i);
    p.emplace_back(1000 + 30 * t + g(rng), 300 * std::sin(t) + g(rng), 200 + 10 * std::cos(2 * t));
  }
  return p;
}
}  // namespace

TEST(ChordLength, ClosedForm) {
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {3, 4, 0}, {3, 4, 5}, {3, 4, 5}, {3, 4, 15}};
  const auto t = chord_length_parameters(p);  // lengths 5, 5, 0, 10 of 20
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t[0], 0.0);
  EXPECT_DOUBLE_EQ(t[1], 0.25);
  EXPECT_DOUBLE_EQ(t[2], 0.5);
  EXPECT_DOUBLE_EQ(t[3], 0.5);
  EXPECT_DOUBLE_EQ(t[4], 1.0);
  std::vector<Eigen::Vector3d> same(4, Eigen::Vector3d(1, 2, 3));
  const auto u = chord_length_parameters(same);
  EXPECT_DOUBLE_EQ(u[1], 1.0 / 3.0);  // all equal: uniform, not NaN
}

TEST(AveragedKnots, ClosedForm) {
  // n+1 = 6 parameters, p = 3: knots 0,0,0,0, (t1+t2+t3)/3, (t2+t3+t4)/3, 1,1,1,1 (eq. 4.17)
  const std::vector<double> t = {0, 0.1, 0.3, 0.6, 0.8, 1.0};
  const auto u = averaged_clamped_knots(t, 3);
  ASSERT_EQ(u.size(), 10u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(u[size_t(i)], 0.0);
  EXPECT_NEAR(u[4], (0.1 + 0.3 + 0.6) / 3, 1e-15);
  EXPECT_NEAR(u[5], (0.3 + 0.6 + 0.8) / 3, 1e-15);
  for (int i = 6; i < 10; ++i) EXPECT_EQ(u[size_t(i)], 1.0);
  EXPECT_THROW(averaged_clamped_knots(std::vector<double>{0, 1}, 3), std::invalid_argument);
}

TEST(BSpline, MatchesScipy) {
  const auto pts = noisy_curve(40, 3);
  const BSplineCurve c = thesis_bspline(pts, 3);
  ASSERT_EQ(c.degree(), 3);
  std::vector<double> cx, cy, cz;
  for (const auto& p : c.control_points())
    cx.push_back(p.x()), cy.push_back(p.y()), cz.push_back(p.z());
  std::vector<double> u;
  for (int i = 0; i <= 200; ++i) u.push_back(i / 200.0);
  const std::string script =
      "import numpy as np\nfrom scipy.interpolate import BSpline\n"
      "k = np.array(" +
      list(c.knots()) +
      ")\n"
      "c = np.array([" +
      list(cx) + "," + list(cy) + "," + list(cz) +
      "]).T\n"
      "u = np.array(" +
      list(u) +
      ")\n"
      "s = BSpline(k, c, 3, extrapolate=False)(u)\n"
      "s[-1] = c[-1]\n"  // scipy is open at the right end
      "print(' '.join('%.12f' % v for v in s.ravel()))\n";
  const auto ref = run_python(script);
  ASSERT_EQ(ref.size(), u.size() * 3);
  const auto got = c.evaluate(u);
  for (size_t i = 0; i < u.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(got[i][k], ref[i * 3 + size_t(k)], 1e-8) << "u " << u[i];
  // Clamped: the ends are the first and last control points (eq. 4.15).
  EXPECT_NEAR((c(0.0) - pts.front()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c(1.0) - pts.back()).norm(), 0.0, 1e-12);
  // Single evaluation and sorted evaluation agree; unsorted input too.
  EXPECT_NEAR((c(0.37) - got[74]).norm(), 0.0, 1e-12);
  std::vector<double> rev(u.rbegin(), u.rend());
  const auto back = c.evaluate(rev);
  EXPECT_NEAR((back[0] - got.back()).norm(), 0.0, 1e-12);
}

TEST(BSpline, ReproducesCubicPolynomial) {
  // A B-spline with the control points of a polynomial curve reproduces it: the Greville
  // abscissae of a cubic with control points on a line of uniform parameter give that line.
  std::vector<Eigen::Vector3d> ctrl;
  const std::vector<double> knots = {0, 0, 0, 0, 0.2, 0.5, 0.7, 1, 1, 1, 1};
  for (size_t i = 0; i + 4 < knots.size(); ++i) {
    const double g = (knots[i + 1] + knots[i + 2] + knots[i + 3]) / 3.0;  // Greville
    ctrl.emplace_back(g, 2 * g - 1, 5.0);
  }
  BSplineCurve c(ctrl, knots, 3);
  for (double u : {0.0, 0.1, 0.33, 0.5, 0.71, 0.99, 1.0}) {
    EXPECT_NEAR(c(u).x(), u, 1e-12);
    EXPECT_NEAR(c(u).y(), 2 * u - 1, 1e-12);
    EXPECT_NEAR(c(u).z(), 5.0, 1e-12);
  }
  EXPECT_THROW(BSplineCurve(ctrl, {0, 1}, 3), std::invalid_argument);
}

TEST(BSpline, DegreeLoweredForFewPoints) {
  std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {10, 0, 0}};
  const auto c = thesis_bspline(two, 3);
  EXPECT_EQ(c.degree(), 1);
  EXPECT_NEAR(c(0.3).x(), 3.0, 1e-12);
  EXPECT_THROW(thesis_bspline(std::vector<Eigen::Vector3d>{{0, 0, 0}}, 3), std::invalid_argument);
}

TEST(Slerp, MatchesScipy) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(1.9, Eigen::Vector3d(-1, 0.5, 0.2).normalized()));
  Eigen::Quaterniond bb = b;
  if (a.dot(bb) < 0) bb.coeffs() = -bb.coeffs();
  std::vector<double> ts = {0, 0.1, 0.25, 0.5, 0.8, 1};
  const std::string script =
      "import numpy as np\nfrom scipy.spatial.transform import Rotation as R, Slerp\n"
      "r = R.from_quat([[" +
      std::to_string(a.x()) + "," + std::to_string(a.y()) + "," + std::to_string(a.z()) + "," +
      std::to_string(a.w()) + "],[" + std::to_string(b.x()) + "," + std::to_string(b.y()) + "," +
      std::to_string(b.z()) + "," + std::to_string(b.w()) + "]])\ns = Slerp([0, 1], r)(" +
      list(ts) +
      ").as_quat()\n"
      "print(' '.join('%.12f' % v for v in s.ravel()))\n";
  const auto ref = run_python(script);
  ASSERT_EQ(ref.size(), ts.size() * 4);
  // Same 6-digit inputs as the script.
  Eigen::Quaterniond a6(std::stod(std::to_string(a.w())), std::stod(std::to_string(a.x())),
                        std::stod(std::to_string(a.y())), std::stod(std::to_string(a.z())));
  Eigen::Quaterniond b6(std::stod(std::to_string(b.w())), std::stod(std::to_string(b.x())),
                        std::stod(std::to_string(b.y())), std::stod(std::to_string(b.z())));
  a6.normalize();
  b6.normalize();
  if (a6.dot(b6) < 0) b6.coeffs() = -b6.coeffs();
  for (size_t i = 0; i < ts.size(); ++i) {
    const Eigen::Quaterniond q = slerp(a6, b6, ts[i]);
    const Eigen::Quaterniond r(ref[i * 4 + 3], ref[i * 4], ref[i * 4 + 1], ref[i * 4 + 2]);
    EXPECT_NEAR(rotation_angle_between(q, r), 0.0, 1e-5) << "t " << ts[i];
  }
}

// Slerp against the axis-angle formula q0 * (t theta about the axis), for rotations from 1e-10
// rad (the lerp branch) to a hair under a half turn, with the end points exact and the other
// hemisphere's sign of q1 giving the same arc.
TEST(Slerp, MatchesTheAxisAngleFormulaFromTinyToHalfTurn) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0, 1);
  const double pi = std::numbers::pi;
  for (double angle : {1e-10, 1e-8, 1e-6, 1e-4, 1e-2, 0.3, 1.0, 2.0, 3.0, pi - 1e-3, pi - 1e-6})
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      const Eigen::Quaterniond q0 = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
      const Eigen::Quaterniond q1 = q0 * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
      for (const Eigen::Quaterniond& end : {q1, Eigen::Quaterniond(-q1.coeffs())})
        for (double t : {0.0, 1e-3, 0.1, 0.25, 0.5, 0.5 + 1e-9, 0.75, 0.9, 1.0}) {
          const Eigen::Quaterniond got = slerp(q0, end, t);
          const Eigen::Quaterniond want =
              q0 * Eigen::Quaterniond(Eigen::AngleAxisd(t * angle, axis));
          EXPECT_LT(rotation_angle_between(got, want), 1e-14) << "angle " << angle << ", t " << t;
          EXPECT_NEAR(got.norm(), 1.0, 1e-15);
          EXPECT_GE(got.coeffs().dot(q0.coeffs()), 0.0);  // in q0's hemisphere
        }
      EXPECT_LT((slerp(q0, q1, 0.0).coeffs() - q0.coeffs()).norm(), 1e-15);
      EXPECT_LT((slerp(q0, q1, 1.0).coeffs() - q1.coeffs()).norm(), 1e-15);
      EXPECT_LT((slerp(q0, Eigen::Quaterniond(-q1.coeffs()), 1.0).coeffs() - q1.coeffs()).norm(),
                1e-15);
    }
}

// Squad's ends are its nodes, whatever the control points.
TEST(Squad, EndsAreTheNodes) {
  const Eigen::Quaterniond qi(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0).normalized()));
  const Eigen::Quaterniond qj(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0, 1, 3).normalized()));
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.7, Eigen::Vector3d(2, -1, 1).normalized()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(0.9, Eigen::Vector3d(-1, 1, 1).normalized()));
  for (const Eigen::Quaterniond& end : {qj, Eigen::Quaterniond(-qj.coeffs())}) {
    EXPECT_LT(rotation_angle_between(squad(qi, end, a, b, 0.0), qi), 1e-15);
    EXPECT_LT(rotation_angle_between(squad(qi, end, a, b, 1.0), qj), 1e-15);
    EXPECT_GE(squad(qi, end, a, b, 1.0).coeffs().dot(qi.coeffs()), 0.0);
    // Just inside the ends: continuous with them.
    EXPECT_LT(rotation_angle_between(squad(qi, end, a, b, 1e-9), qi), 1e-8);
    EXPECT_LT(rotation_angle_between(squad(qi, end, a, b, 1 - 1e-9), qj), 1e-8);
  }
}

TEST(QuaternionSigns, PositiveWAndNearAreTheSameRotation) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, -2, 0.5).normalized()));
  const Eigen::Quaterniond neg(-q.coeffs());
  ASSERT_LT(neg.w(), 0);
  const Eigen::Quaterniond p = mimic::quaternion_positive_w(neg);
  EXPECT_GE(p.w(), 0);
  EXPECT_NEAR((p.coeffs() - q.coeffs()).norm(), 0, 1e-15);  // q.w() = cos(1.25) > 0
  EXPECT_NEAR((p.toRotationMatrix() - neg.toRotationMatrix()).norm(), 0, 1e-12);
  EXPECT_EQ(mimic::quaternion_positive_w(q).coeffs(), q.coeffs());
  // quaternion_near takes the sign of the reference's hemisphere.
  EXPECT_GT(mimic::quaternion_near(neg, q).coeffs().dot(q.coeffs()), 0);
  EXPECT_LT(mimic::quaternion_near(q, neg).coeffs().dot(q.coeffs()), 0);
}

TEST(QuaternionLogExp, RoundTripAndClosedForm) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, -0.4, 0.9).normalized();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.2, axis));
  EXPECT_NEAR((quat_log(q) - 0.6 * axis).norm(), 0.0, 1e-12);  // ln q = (theta/2) axis
  EXPECT_NEAR(rotation_angle_between(quat_exp(quat_log(q)), q), 0.0, 1e-12);
}

// All rotations about one axis commute: Squad reduces to scalar interpolation of the angles, with
// control angles sigma_i = phi_i - ((phi_{i+1} - phi_i) + (phi_{i-1} - phi_i)) / 4 (eq. 4.21) and
// Squad = lerp(lerp(phi_i, phi_{i+1}, t), lerp(sigma_i, sigma_{i+1}, t), 2t(1-t)) (eq. 4.20).
TEST(Squad, SingleAxisClosedForm) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
  const std::vector<double> phi = {0.0, 0.2, 0.7, 0.8, 1.4};
  std::vector<Eigen::Quaterniond> q;
  for (double f : phi) q.emplace_back(Eigen::AngleAxisd(f, axis));
  const SquadSpline sp(q);
  auto sigma = [&](size_t i) {
    if (i == 0 || i + 1 == phi.size()) return phi[i];
    return phi[i] - ((phi[i + 1] - phi[i]) + (phi[i - 1] - phi[i])) / 4.0;
  };
  for (size_t i = 0; i + 1 < phi.size(); ++i)
    for (double t : {0.0, 0.25, 0.5, 0.9, 1.0}) {
      const double a = phi[i] + t * (phi[i + 1] - phi[i]);
      const double b = sigma(i) + t * (sigma(i + 1) - sigma(i));
      const double want = a + 2 * t * (1 - t) * (b - a);
      const Eigen::AngleAxisd got(sp(i, t));
      const double signed_angle = got.angle() * (got.axis().dot(axis) >= 0 ? 1 : -1);
      EXPECT_NEAR(signed_angle, want, 1e-9) << "segment " << i << " t " << t;
    }
}

// The resampling of a whole spline: on one axis the closed form above at t = j / k, and on any
// nodes (signs mixed) the values of SquadSpline itself, then the last node.
TEST(Squad, SamplesAreTheSplineAtEvenParameters) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
  const std::vector<double> phi = {0.0, 0.2, 0.7, 0.8, 1.4};
  std::vector<Eigen::Quaterniond> q;
  for (double f : phi) q.emplace_back(Eigen::AngleAxisd(f, axis));
  auto sigma = [&](size_t i) {
    if (i == 0 || i + 1 == phi.size()) return phi[i];
    return phi[i] - ((phi[i + 1] - phi[i]) + (phi[i - 1] - phi[i])) / 4.0;
  };
  const int k = 4;
  const auto samples = squad_samples(q, k);
  ASSERT_EQ(samples.size(), (phi.size() - 1) * k + 1);
  for (size_t i = 0; i + 1 < phi.size(); ++i)
    for (int j = 0; j < k; ++j) {
      const double t = double(j) / k;
      const double a = phi[i] + t * (phi[i + 1] - phi[i]);
      const double b = sigma(i) + t * (sigma(i + 1) - sigma(i));
      const Eigen::AngleAxisd got(samples[i * k + size_t(j)]);
      const double signed_angle = got.angle() * (got.axis().dot(axis) >= 0 ? 1 : -1);
      EXPECT_NEAR(signed_angle, a + 2 * t * (1 - t) * (b - a), 1e-9) << i << ", " << t;
    }
  EXPECT_LT(rotation_angle_between(samples.back(), q.back()), 1e-15);

  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0, 1);
  std::vector<Eigen::Quaterniond> r;
  for (int i = 0; i < 30; ++i)
    r.push_back(Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized());
  for (int kk : {1, 3, 4}) {
    const SquadSpline sp(r);
    const auto got = squad_samples(r, kk);
    ASSERT_EQ(got.size(), (r.size() - 1) * size_t(kk) + 1);
    for (size_t i = 0; i + 1 < r.size(); ++i)
      for (int j = 0; j < kk; ++j)
        EXPECT_EQ(got[i * size_t(kk) + size_t(j)].coeffs(), sp(i, double(j) / kk).coeffs());
    EXPECT_EQ(got.back().coeffs(), sp.nodes().back().coeffs());
  }
}

TEST(Squad, UniformRotationIsSlerp) {
  // Equally spaced rotations: s_i = q_i and Squad is Slerp.
  const Eigen::Vector3d axis(0, 0, 1);
  std::vector<Eigen::Quaterniond> q;
  for (int i = 0; i < 5; ++i) q.emplace_back(Eigen::AngleAxisd(0.3 * i, axis));
  EXPECT_NEAR(rotation_angle_between(squad_control(q[0], q[1], q[2]), q[1]), 0.0, 1e-12);
  EXPECT_NEAR(rotation_angle_between(squad(q[1], q[2], q[1], q[2], 0.4), slerp(q[1], q[2], 0.4)),
              0.0, 1e-12);
}

TEST(SquadFilter, RemovesAnOutlierAndKeepsEnds) {
  // A smooth rotation with one disturbed sample: weight 0 replaces it with the Squad estimate of
  // its neighbours (close to the true angle), weight 1 keeps the measurement.
  const Eigen::Vector3d axis(0, 1, 0);
  std::vector<Eigen::Quaterniond> q;
  for (int i = 0; i < 9; ++i) q.emplace_back(Eigen::AngleAxisd(0.1 * i, axis));
  const Eigen::Quaterniond truth4 = q[4];
  q[4] = q[4] * Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
  for (auto& x : q) x.coeffs() *= (&x - &q[0]) % 2 ? -1.0 : 1.0;  // random-looking signs
  const auto f0 = squad_filter(q, 0.0);
  const auto f1 = squad_filter(q, 1.0);
  EXPECT_LT(rotation_angle_between(f0[4], truth4), 0.01);
  EXPECT_NEAR(rotation_angle_between(f1[4], q[4]), 0.0, 1e-9);
  EXPECT_NEAR(rotation_angle_between(f0.front(), q.front()), 0.0, 1e-12);
  EXPECT_NEAR(rotation_angle_between(f0.back(), q.back()), 0.0, 1e-12);
  for (size_t i = 1; i < f0.size(); ++i) EXPECT_GE(f0[i - 1].dot(f0[i]), 0.0);  // consistent signs
}

TEST(LineFit, MatchesNumpySvd) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vector4d> pts;
  std::vector<double> flat;
  for (int i = 0; i < 50; ++i) {
    Vector4d p;
    p << 10 + 3.0 * i + g(rng), -2.0 * i + g(rng), 0.5 * i + g(rng), 0.1 * i;
    pts.push_back(p);
    for (int k = 0; k < 4; ++k) flat.push_back(p[k]);
  }
  const auto ref = run_python("import numpy as np\nM = np.array(" + list(flat) +
                              ").reshape(-1, 4)\nm = M.mean(0)\nA = M - m\n"
                              "U, S, Vt = np.linalg.svd(A.T @ A)\n"
                              "print(' '.join('%.12f' % v for v in list(m) + list(Vt[0])))\n");
  ASSERT_EQ(ref.size(), 8u);
  const Line4 l = fit_line(pts);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(l.point[k], ref[size_t(k)], 1e-9);
  const double sign = l.direction.dot(Vector4d(ref[4], ref[5], ref[6], ref[7])) >= 0 ? 1 : -1;
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(l.direction[k], sign * ref[size_t(4 + k)], 1e-9);
  // A point at distance 5 off the line (orthogonal to it): squared distance 25.
  Vector4d off = Vector4d::Zero();
  off[3] = 1;
  off -= off.dot(l.direction) * l.direction;
  EXPECT_NEAR(l.squared_distance(l.point + 5 * off.normalized()), 25.0, 1e-9);
}

TEST(LineFit, RecursiveSplitsCornersAndBacktracks) {
  // Out along x and back along the same line (a back-track), then up in z; time grows uniformly.
  std::vector<Vector4d> pts;
  for (int i = 0; i <= 20; ++i) pts.push_back(Vector4d(10.0 * i, 0, 0, 10.0 * i));
  for (int i = 1; i <= 20; ++i) pts.push_back(Vector4d(200 - 10.0 * i, 0, 0, 200 + 10.0 * i));
  for (int i = 1; i <= 10; ++i) pts.push_back(Vector4d(0, 0, 10.0 * i, 400 + 10.0 * i));
  const auto breaks = recursive_line_breaks(pts, 1.0);
  ASSERT_EQ(breaks.size(), 4u);  // three lines
  EXPECT_EQ(breaks[0], 0u);
  EXPECT_EQ(breaks[1], 20u);
  EXPECT_EQ(breaks[2], 40u);
  EXPECT_EQ(breaks[3], 50u);
  // Without time the back-track folds onto the outward line (the thesis' Fig. 4.24 a): the first
  // 41 points fit one 3D line.
  std::vector<Vector4d> flat(pts.begin(), pts.begin() + 41);
  for (auto& p : flat) p[3] = 0;
  EXPECT_EQ(recursive_line_breaks(flat, 1.0).size(), 2u);
  // A long straight path stays one line; an empty one has no breaks.
  std::vector<Vector4d> line;
  for (int i = 0; i < 100000; ++i) line.push_back(Vector4d(i, 2.0 * i, 0, i));
  EXPECT_EQ(recursive_line_breaks(line, 0.1).size(), 2u);
  EXPECT_TRUE(recursive_line_breaks(std::vector<Vector4d>{}, 1.0).empty());
}
