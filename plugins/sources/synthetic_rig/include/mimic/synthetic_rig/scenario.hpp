// Scripted demonstrations for the synthetic rig: the marker pose as a function of time, which LEDs
// are lit, the frame instants and the I/O events.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mimic/calibration_grid.hpp"
#include "mimic/packets/io_event.hpp"
#include "mimic/robot_cell.hpp"

namespace mimic::sim {

// x_world = orientation * x_marker + position_mm (the MarkerPose convention).
struct Pose {
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct Scenario {
  std::string name;
  std::vector<int64_t> frame_index;  // frame numbers (the csv scenario may skip some)
  std::vector<double> frame_t_s;     // trigger instants, increasing
  std::function<Pose(double t_s)> pose_at;
  // The colour index lit at time t, or -1 when every LED is lit.
  std::function<int(double t_s)> lit_colour = [](double) { return -1; };
  std::vector<IoEvent> events;  // sorted by time
  // calibration_grid: the nodes as the robot reports them (grid.csv), frame k at node k; the pose
  // of frame k is the node plus the robot's positioning error.
  std::vector<GridNode> grid;
};

// The poses at `samples` instants spread evenly over the exposure that opens at t_s: the motion
// the sensor integrates into one frame (thesis §5.2.2.2, 3 ms exposure).
std::vector<Pose> exposure_poses(const Scenario& s, double t_s, double exposure_s, int samples);

struct ScenarioOptions {
  double fps = 25.0;
  uint64_t seed = 1;
  int samples_per_pose = 10;  // grid and orientations: frames at each still pose
  int colour_count = 5;       // colour_calibration: colours lit one after the other
  // calibration_grid: the box and spacing of the nodes (mimic::grid_nodes) and the robot's
  // positioning error (per axis, standard deviation, seeded).
  // By default the workspace of the `robot` resource's defaults (11 x 11 x 5 = 605 nodes).
  Eigen::Vector3d grid_min_mm = RobotCell{}.workspace_min_mm;
  Eigen::Vector3d grid_max_mm = RobotCell{}.workspace_max_mm;
  double grid_spacing_mm = 100.0;
  double robot_noise_mm = 0.1;
};

// Thesis §5.2.4, Fig. 5.20: a spray-painting demonstration over an 800 x 800 mm baking tray on a
// turntable centred at (1200, 0) mm: four 13 s passes (x advancing linearly, y swinging side to
// side coast to coast with wrist rotation, z almost constant ~200 mm above the tray), spray on
// during each pass, the turntable turning in the 2 s pause between passes. 60 s = 1500 frames at
// 25 fps. Small seeded hand jitter.
Scenario spray_scenario(const ScenarioOptions& o);
// Thesis §5.2.3: the marker still at the nodes of a 100 mm grid over the workspace (10 x 10 x 3 =
// 300 nodes x in [750, 1650], y in [-450, 450], z in {100, 200, 300}, plus 5 nodes on the
// workspace axis at z = 0 .. 400: 305 positions), samples_per_pose frames at each.
Scenario grid_scenario(const ScenarioOptions& o);
// Thesis §5.2.3: 5 positions x 60 orientations R = Rz(c) Ry(b) Rx(a), a in {0, 30, 60},
// b in {0, 30, 60, 90}, c in {-60, -30, 0, 30, 60} deg, samples_per_pose frames at each.
Scenario orientations_scenario(const ScenarioOptions& o);
// Thesis §5.2.2.1: one colour lit at a time while the marker sweeps the workspace and spins;
// 12 s per colour. An IoEvent "lit_colour" (value = colour index) marks each change.
Scenario colour_calibration_scenario(const ScenarioOptions& o);
// Thesis §4.2, §5.2.1: the robot carries a single calibration LED through the nodes of
// mimic::grid_nodes(grid_min_mm, grid_max_mm, grid_spacing_mm) (serpentine order), stops at each
// and flashes it once: one frame per node, frame k at node k, 1 s of travel between nodes. The LED
// is where the robot really is: the node plus a seeded normal error of robot_noise_mm per axis;
// `grid` keeps the nominal nodes the robot reports. Orientation: identity (a point LED has none).
// Throws std::runtime_error on an empty box, a non-positive spacing or a negative noise.
Scenario calibration_grid_scenario(const ScenarioOptions& o);
// Poses from a CSV file with header `frame,t,x,y,z,qw,qx,qy,qz` (t in s, x y z in mm, quaternion
// x_world = q * x_marker + p); between rows the pose is interpolated (linear / slerp). Throws
// std::runtime_error naming the file and line on bad input.
Scenario csv_scenario(const std::filesystem::path& file);

Scenario make_scenario(const std::string& name, const ScenarioOptions& o,
                       const std::filesystem::path& csv = {});

}  // namespace mimic::sim
