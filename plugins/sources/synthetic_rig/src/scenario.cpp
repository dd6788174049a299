// Scripted demonstrations for the synthetic rig. See scenario.hpp.
#include "mimic/synthetic_rig/scenario.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "mimic/geometry/quaternion_interp.hpp"

namespace mimic::sim {

namespace {

double deg(double d) { return d * std::numbers::pi / 180.0; }

Eigen::Quaterniond rpy(double rx_deg, double ry_deg, double rz_deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg(rz_deg), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(deg(ry_deg), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(deg(rx_deg), Eigen::Vector3d::UnitX()));
}

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

Pose blend(const Pose& a, const Pose& b, double s) {
  Pose p;
  p.position_mm = a.position_mm + s * (b.position_mm - a.position_mm);
  p.orientation = slerp(a.orientation, b.orientation, s);
  return p;
}

void fill_frames(Scenario& s, size_t n, double fps) {
  for (size_t i = 0; i < n; ++i) {
    s.frame_index.push_back(static_cast<int64_t>(i));
    s.frame_t_s.push_back(static_cast<double>(i) / fps);
  }
}

// Hand jitter: a few incommensurate sinusoids with seeded phases (tremor of ~1 mm, ~0.5 deg).
struct Jitter {
  double phase[6][3];
  explicit Jitter(uint64_t seed) {
    std::mt19937_64 rng(seed * 7919 + 17);
    std::uniform_real_distribution<double> u(0.0, 2.0 * std::numbers::pi);
    for (auto& p : phase)
      for (double& v : p) v = u(rng);
  }
  Eigen::Vector3d position(double t) const {
    return sines(t, {0.6, 0.4, 0.25}, {1.3, 3.7, 8.9}, 0);
  }
  Eigen::Vector3d angles_deg(double t) const {
    return sines(t, {0.3, 0.2, 0.1}, {0.9, 2.9, 7.1}, 3);
  }

 private:
  // Per axis k: sum over i of amplitude[i] sin(2 pi f_hz[i] t + phase[first + i][k]).
  Eigen::Vector3d sines(double t, const std::array<double, 3>& amplitude,
                        const std::array<double, 3>& f_hz, int first) const {
    Eigen::Vector3d d;
    for (int k = 0; k < 3; ++k)
      d[k] = amplitude[0] * std::sin(2 * std::numbers::pi * f_hz[0] * t + phase[first][k]) +
             amplitude[1] * std::sin(2 * std::numbers::pi * f_hz[1] * t + phase[first + 1][k]) +
             amplitude[2] * std::sin(2 * std::numbers::pi * f_hz[2] * t + phase[first + 2][k]);
    return d;
  }
};

}  // namespace

Scenario spray_scenario(const ScenarioOptions& o) {
  // Timeline (s): approach 1, then 4 passes of 13 with 2 s pauses (turntable), retreat 1: 60 s.
  constexpr double kApproach = 1.0, kPass = 13.0, kPause = 2.0, kSwing = 1.6;
  constexpr int kPasses = 4;
  const double total = kApproach + kPasses * kPass + (kPasses - 1) * kPause + 1.0;
  // The marker is mounted under the gun (thesis Fig. 5.3) in an arbitrary orientation.
  const Eigen::Quaterniond mount = rpy(8.0, -12.0, 17.0);
  const auto jitter = std::make_shared<Jitter>(o.seed);

  // Pass k at time tau in [0, kPass]: x from 800 to 1600 at constant speed, y coast to coast over
  // the 800 mm tray (a rounded triangle wave: constant speed with U-turns), z ~200 mm above it.
  auto pass_pose = [=](int k, double tau) {
    const double amplitude = 440.0 + 8.0 * k;
    const double phi = 2.0 * std::numbers::pi * tau / kSwing + std::numbers::pi / 2.0;
    const double sharp = 0.97;
    const double tri = std::asin(sharp * std::sin(phi)) / std::asin(sharp);  // -1 .. 1
    const double dtri = std::cos(phi);  // sign of the swing velocity
    Pose p;
    p.position_mm =
        Eigen::Vector3d(800.0 + 800.0 * tau / kPass, amplitude * tri,
                        205.0 + 4.0 * k + 6.0 * std::sin(2 * std::numbers::pi * tau / 9.0));
    // Wrist: the painter rolls the gun about the progression axis with the swing (spraying
    // towards the tray centre at the edges) and tilts it into the direction of travel.
    const double roll = -18.0 * tri, tilt = 10.0 * dtri,
                 yaw = 6.0 * std::sin(2 * std::numbers::pi * tau / kPass);
    p.orientation = rpy(roll, tilt, yaw) * mount;
    return p;
  };
  auto pass_start = [](int k) { return kApproach + k * (kPass + kPause); };

  Scenario s;
  s.name = "spray";
  fill_frames(s, static_cast<size_t>(std::llround(total * o.fps)), o.fps);
  s.pose_at = [=](double t) {
    Pose p;
    if (t < kApproach) {
      Pose start = pass_pose(0, 0.0);
      Pose from = start;
      // The gun comes in from above the tray's near corner, inside the robot's workspace (the
      // robot will repeat the approach, so it must be reachable).
      from.position_mm += Eigen::Vector3d(-80.0, 30.0, 150.0);
      from.orientation = rpy(-30.0, 0.0, 0.0) * start.orientation;
      p = blend(from, start, smoothstep(t / kApproach));
    } else {
      int k = std::min(kPasses - 1, static_cast<int>((t - kApproach) / (kPass + kPause)));
      const double tau = t - pass_start(k);
      if (tau <= kPass) {
        p = pass_pose(k, tau);
      } else if (k + 1 < kPasses) {
        // Pause: back to the start of the next pass over a lifted arc, spray off.
        const double s01 = (tau - kPass) / kPause;
        p = blend(pass_pose(k, kPass), pass_pose(k + 1, 0.0), smoothstep(s01));
        p.position_mm.z() += 140.0 * std::sin(std::numbers::pi * s01);
      } else {
        const double s01 = std::min(1.0, tau - kPass);
        Pose to = pass_pose(k, kPass);
        to.position_mm += Eigen::Vector3d(60.0, -100.0, 200.0);
        p = blend(pass_pose(k, kPass), to, smoothstep(s01));
      }
    }
    const Eigen::Vector3d a = jitter->angles_deg(t);
    p.position_mm += jitter->position(t);
    p.orientation = rpy(a.x(), a.y(), a.z()) * p.orientation;
    return p;
  };
  for (int k = 0; k < kPasses; ++k) {
    s.events.push_back({pass_start(k) + 0.1, "spray", 1.0});
    s.events.push_back({pass_start(k) + kPass - 0.1, "spray", 0.0});
    if (k + 1 < kPasses) {
      s.events.push_back({pass_start(k) + kPass + 0.2, "turntable", 1.0});
      s.events.push_back({pass_start(k) + kPass + 1.7, "turntable", 0.0});
    }
  }
  return s;
}

namespace {

// Still poses, `samples` frames each at the frame rate, 1 s of travel (no frames) between them.
Scenario still_poses(const std::string& name, std::vector<Pose> poses, int samples, double fps) {
  Scenario s;
  s.name = name;
  const double period = samples / fps + 1.0;
  int64_t n = 0;
  for (size_t k = 0; k < poses.size(); ++k)
    for (int j = 0; j < samples; ++j) {
      s.frame_index.push_back(n++);
      s.frame_t_s.push_back(k * period + j / fps);
    }
  auto shared = std::make_shared<std::vector<Pose>>(std::move(poses));
  s.pose_at = [shared, period](double t) {
    // The epsilon keeps a frame at k * period (rounded down by floating point) at node k.
    const auto k = static_cast<size_t>(std::max(0.0, std::floor(t / period + 1e-9)));
    return (*shared)[std::min(k, shared->size() - 1)];
  };
  return s;
}

}  // namespace

Scenario grid_scenario(const ScenarioOptions& o) {
  std::vector<Pose> poses;
  const Eigen::Quaterniond q = rpy(8.0, -12.0, 17.0);  // the spray scenario's mounting
  for (int iz = 0; iz < 3; ++iz)
    for (int iy = 0; iy < 10; ++iy)
      for (int ix = 0; ix < 10; ++ix) {
        // Serpentine order, as a robot would sweep the grid.
        const int x = (iy % 2 == 0) ? ix : 9 - ix;
        poses.push_back(
            {Eigen::Vector3d(750.0 + 100.0 * x, -450.0 + 100.0 * iy, 100.0 + 100.0 * iz), q});
      }
  for (int iz = 0; iz <= 4; ++iz) poses.push_back({Eigen::Vector3d(1200.0, 0.0, 100.0 * iz), q});
  return still_poses("grid", std::move(poses), o.samples_per_pose, o.fps);
}

Scenario orientations_scenario(const ScenarioOptions& o) {
  const std::vector<Eigen::Vector3d> positions = {
      {1200, 0, 200}, {900, -300, 150}, {1500, -300, 250}, {900, 300, 250}, {1500, 300, 150}};
  std::vector<Pose> poses;
  for (const auto& p : positions)
    for (double a : {0.0, 30.0, 60.0})
      for (double b : {0.0, 30.0, 60.0, 90.0})
        for (double c : {-60.0, -30.0, 0.0, 30.0, 60.0}) poses.push_back({p, rpy(a, b, c)});
  return still_poses("orientations", std::move(poses), o.samples_per_pose, o.fps);
}

Scenario calibration_grid_scenario(const ScenarioOptions& o) {
  if (!(o.robot_noise_mm >= 0.0) || !std::isfinite(o.robot_noise_mm))
    throw std::runtime_error("calibration grid: robot noise must be a finite number >= 0 mm");
  const auto box = [&] {
    auto v = [](const Eigen::Vector3d& x) {
      std::ostringstream ss;
      ss << "[" << x.x() << ", " << x.y() << ", " << x.z() << "]";
      return ss.str();
    };
    std::ostringstream ss;
    ss << "calibration grid from " << v(o.grid_min_mm) << " to " << v(o.grid_max_mm) << " mm at "
       << o.grid_spacing_mm << " mm spacing";
    return ss.str();
  };
  // A capture has one image per node: refuse a box that would be millions of images before
  // allocating them.
  if (o.grid_spacing_mm > 0.0 && std::isfinite(o.grid_spacing_mm)) {
    double count = 1.0;
    for (int k = 0; k < 3; ++k)
      count *= std::max(
          0.0, std::floor((o.grid_max_mm[k] - o.grid_min_mm[k]) / o.grid_spacing_mm + 1e-9) + 1.0);
    if (!(count <= 1e6))
      throw std::runtime_error(box() + ": more than a million nodes; use a larger spacing");
  }
  std::vector<GridNode> nodes;
  try {
    nodes = grid_nodes(o.grid_min_mm, o.grid_max_mm, o.grid_spacing_mm);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(box() + ": " + e.what());
  }
  // The robot's positioning error at each stop: where the LED really is, drawn once per node.
  std::mt19937_64 rng(o.seed * 0x9E3779B97F4A7C15ull + 0xCA1B);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Pose> poses;
  poses.reserve(nodes.size());
  for (const auto& n : nodes) {
    Pose p;
    const Eigen::Vector3d e(gauss(rng), gauss(rng), gauss(rng));
    p.position_mm = n.position_mm + o.robot_noise_mm * e;
    poses.push_back(p);
  }
  Scenario s = still_poses("calibration_grid", std::move(poses), 1, o.fps);
  s.grid = std::move(nodes);
  return s;
}

Scenario colour_calibration_scenario(const ScenarioOptions& o) {
  constexpr double kPerColour = 12.0;
  const int colours = std::max(1, o.colour_count);
  Scenario s;
  s.name = "colour_calibration";
  fill_frames(s, static_cast<size_t>(std::llround(colours * kPerColour * o.fps)), o.fps);
  s.pose_at = [](double t) {
    // A Lissajous sweep over the whole workspace while the marker tumbles, so that every LED of
    // the lit colour is seen from many directions and distances.
    Pose p;
    p.position_mm = Eigen::Vector3d(1200.0 + 480.0 * std::sin(2 * std::numbers::pi * t / 5.3),
                                    480.0 * std::sin(2 * std::numbers::pi * t / 3.7 + 0.5),
                                    200.0 + 180.0 * std::sin(2 * std::numbers::pi * t / 2.9 + 1.0));
    p.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.9 * t, Eigen::Vector3d(0.3, 0.5, 1.0).normalized()) *
                           Eigen::AngleAxisd(0.37 * t, Eigen::Vector3d::UnitX()));
    return p;
  };
  s.lit_colour = [colours](double t) {
    return std::clamp(static_cast<int>(t / kPerColour), 0, colours - 1);
  };
  for (int c = 0; c < colours; ++c) s.events.push_back({c * kPerColour, "lit_colour", double(c)});
  return s;
}

Scenario csv_scenario(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("pose CSV " + file.string() + ": cannot be opened");
  auto where = [&](size_t line) {
    return "pose CSV " + file.string() + ":" + std::to_string(line);
  };
  std::string line;
  size_t n = 0;
  if (!std::getline(in, line)) throw std::runtime_error(where(1) + ": the file is empty");
  ++n;
  {
    std::string header;
    for (char c : line)
      if (!std::isspace(static_cast<unsigned char>(c))) header += c;
    if (header != "frame,t,x,y,z,qw,qx,qy,qz")
      throw std::runtime_error(
          where(1) + ": expected the header frame,t,x,y,z,qw,qx,qy,qz, found '" + line + "'");
  }
  auto rows = std::make_shared<std::vector<std::pair<double, Pose>>>();
  Scenario s;
  s.name = "csv";
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double d = std::strtod(cell.c_str(), &end);
      while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
      if (cell.empty() || !end || *end != '\0' || !std::isfinite(d))
        throw std::runtime_error(where(n) + ": '" + cell + "' is not a finite number");
      v.push_back(d);
    }
    if (v.size() != 9)
      throw std::runtime_error(where(n) + ": expected 9 columns, found " +
                               std::to_string(v.size()));
    if (!s.frame_t_s.empty() && !(v[1] > s.frame_t_s.back()))
      throw std::runtime_error(where(n) + ": time " + std::to_string(v[1]) +
                               " s does not increase");
    Eigen::Quaterniond q(v[5], v[6], v[7], v[8]);
    const double norm = q.norm();
    if (std::abs(norm - 1.0) > 1e-3)
      throw std::runtime_error(where(n) + ": quaternion norm " + std::to_string(norm) +
                               " is not 1");
    q.normalize();
    s.frame_index.push_back(static_cast<int64_t>(std::llround(v[0])));
    s.frame_t_s.push_back(v[1]);
    rows->push_back({v[1], Pose{Eigen::Vector3d(v[2], v[3], v[4]), q}});
  }
  if (rows->empty()) throw std::runtime_error(where(n) + ": no pose rows");
  s.pose_at = [rows](double t) {
    const auto& r = *rows;
    if (t <= r.front().first) return r.front().second;
    if (t >= r.back().first) return r.back().second;
    auto it = std::upper_bound(r.begin(), r.end(), t,
                               [](double x, const auto& row) { return x < row.first; });
    const auto& b = *it;
    const auto& a = *(it - 1);
    return blend(a.second, b.second, (t - a.first) / (b.first - a.first));
  };
  return s;
}

std::vector<Pose> exposure_poses(const Scenario& s, double t_s, double exposure_s, int samples) {
  std::vector<Pose> out;
  out.reserve(static_cast<size_t>(std::max(samples, 0)));
  for (int k = 0; k < samples; ++k)
    out.push_back(s.pose_at(t_s + (k + 0.5) / samples * exposure_s));
  return out;
}

Scenario make_scenario(const std::string& name, const ScenarioOptions& o,
                       const std::filesystem::path& csv) {
  if (name == "spray") return spray_scenario(o);
  if (name == "grid") return grid_scenario(o);
  if (name == "orientations") return orientations_scenario(o);
  if (name == "colour_calibration") return colour_calibration_scenario(o);
  if (name == "calibration_grid") return calibration_grid_scenario(o);
  if (name == "csv") {
    if (csv.empty())
      throw std::runtime_error("scenario csv needs the parameter 'poses' (a CSV file)");
    return csv_scenario(csv);
  }
  throw std::runtime_error(
      "unknown scenario '" + name +
      "' (spray, grid, orientations, colour_calibration, calibration_grid, csv)");
}

}  // namespace mimic::sim
