// mimic-accuracy TRUTH.csv POSES.csv [--gross-mm 10] [--gross-deg 10]
//
// Compares a pose CSV (poses_csv) with the true poses (the synthetic rig's `truth` port written
// by poses_csv), joined on the frame number, and prints:
//  - success in the form of thesis Table 5.4 (complete poses, lost frames by reason, and gross
//    errors: status ok but position off by > 10 mm or orientation by > 10 deg);
//  - Table 5.5: per axis mean error, mean absolute error, max absolute error, standard deviation
//    of x, y, z (mm) and Rx, Ry, Rz (deg: the components of the rotation vector of
//    q_est * q_true^-1, the orientation error expressed in the world frame);
//  - Table 5.6: Euclidean position error E = |M - M~| and shortest angle
//    theta = 2 acos |<q_M, q_M~>| (deg): mean, max, standard deviation.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "mimic/trajectory_io.hpp"

namespace {

struct Stats {
  std::vector<double> v;
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? NAN : s / v.size();
  }
  double mae() const {
    double s = 0;
    for (double x : v) s += std::abs(x);
    return v.empty() ? NAN : s / v.size();
  }
  double max_abs() const {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return v.empty() ? NAN : m;
  }
  double max() const { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }
  double std() const {
    if (v.size() < 2) return NAN;
    const double m = mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  }
};

int usage() {
  std::fprintf(stderr,
               "usage: mimic-accuracy TRUTH.csv POSES.csv [--gross-mm MM] [--gross-deg DEG]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  double gross_mm = 10.0, gross_deg = 10.0;
  for (int i = 3; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--gross-mm") && i + 1 < argc)
      gross_mm = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--gross-deg") && i + 1 < argc)
      gross_deg = std::atof(argv[++i]);
    else
      return usage();
  }
  try {
    const auto truth = mimic::read_pose_csv(argv[1]);
    const auto poses = mimic::read_pose_csv(argv[2]);
    std::map<int64_t, const mimic::MarkerPose*> by_frame;
    for (const auto& t : truth) by_frame[t.frame] = &t;
    Stats ax[6], E, theta;
    int matched = 0, ok = 0, gross = 0;
    std::map<std::string, int> reasons;
    double worst_e = 0, worst_a = 0;
    for (const auto& p : poses) {
      const auto it = by_frame.find(p.frame);
      if (it == by_frame.end()) continue;
      ++matched;
      if (p.status != mimic::PoseStatus::ok) {
        std::string r = p.lost_reason;
        // Group by the reason's wording, not its numbers.
        for (char& c : r)
          if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') c = '#';
        ++reasons[r];
        continue;
      }
      ++ok;
      const auto& t = *it->second;
      const Eigen::Vector3d d = p.position_mm - t.position_mm;
      Eigen::Quaterniond qe = p.orientation.normalized() * t.orientation.normalized().inverse();
      if (qe.w() < 0) qe.coeffs() *= -1;
      const Eigen::AngleAxisd aa(qe);
      const Eigen::Vector3d rv = aa.axis() * aa.angle() * 180.0 / M_PI;
      for (int k = 0; k < 3; ++k) {
        ax[k].v.push_back(d(k));
        ax[3 + k].v.push_back(rv(k));
      }
      const double e = d.norm();
      const double a =
          2.0 *
          std::acos(
              std::min(1.0, std::abs(p.orientation.normalized().dot(t.orientation.normalized())))) *
          180.0 / M_PI;
      E.v.push_back(e);
      theta.v.push_back(a);
      worst_e = std::max(worst_e, e);
      worst_a = std::max(worst_a, a);
      if (e > gross_mm || a > gross_deg) ++gross;
    }
    std::printf("Pose estimation (thesis Table 5.4 form): %zu true frames, %d with a pose row\n",
                truth.size(), matched);
    std::printf("  complete pose: success %d (%.3f %%), failure (lost) %d (%.3f %%)\n", ok,
                matched ? 100.0 * ok / matched : 0.0, matched - ok,
                matched ? 100.0 * (matched - ok) / matched : 0.0);
    std::printf("  gross errors (status ok, > %.0f mm or > %.0f deg): %d\n", gross_mm, gross_deg,
                gross);
    for (const auto& [r, n] : reasons) std::printf("  lost %5d  %s\n", n, r.c_str());
    std::printf("\nMarker pose error (thesis Table 5.5 form; mm, deg)\n");
    std::printf("  %-22s %8s %8s %8s %8s %8s %8s\n", "", "x", "y", "z", "Rx", "Ry", "Rz");
    auto row = [&](const char* name, double (Stats::*f)() const) {
      std::printf("  %-22s", name);
      for (auto& s : ax) std::printf(" %8.3f", (s.*f)());
      std::printf("\n");
    };
    row("Mean Error", &Stats::mean);
    row("Mean Absolute Error", &Stats::mae);
    row("Max. Absolute Error", &Stats::max_abs);
    row("Standard Deviation", &Stats::std);
    std::printf("\nEuclidean position error E and shortest angle theta (thesis Table 5.6 form)\n");
    std::printf("  %-22s %8s %8s\n", "", "E (mm)", "th (deg)");
    std::printf("  %-22s %8.3f %8.3f\n", "Mean Error", E.mean(), theta.mean());
    std::printf("  %-22s %8.3f %8.3f\n", "Max Error", E.max(), theta.max());
    std::printf("  %-22s %8.3f %8.3f\n", "Std. Deviation", E.std(), theta.std());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mimic-accuracy: %s\n", e.what());
    return 1;
  }
}
