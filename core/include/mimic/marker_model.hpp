// A luminous marker: LEDs on a sphere with colours and neighbours (thesis §4.3.1.1, Table 4.3),
// loaded from YAML (pipelines/markers/dodecahedron20.yaml).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace mimic {

struct MarkerLed {
  int id = 0;
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();  // marker frame, centre at the origin
  int colour = 0;               // index into MarkerModel::colours
  std::vector<int> neighbours;  // LED ids
};

struct MarkerColour {
  std::string name;  // red, green, blue, yellow, purple
  double hue_min_deg = 0.0, hue_max_deg = 0.0;  // default class interval (may wrap through 0)
};

struct MarkerModel {
  std::string name;
  double radius_mm = 50.0;
  double emission_half_angle_deg = 60.0;
  std::vector<MarkerColour> colours;
  std::vector<MarkerLed> leds;
};

// Throws std::runtime_error naming the file and the LED for every violation (stars not unique,
// neighbours not symmetric, a position off the sphere).
MarkerModel read_marker_model(const std::filesystem::path& file);

}  // namespace mimic
