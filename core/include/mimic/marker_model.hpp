// A luminous marker: LEDs on a sphere with colours and neighbours (thesis §4.3.1.1, Table 4.3),
// loaded from YAML (pipelines/markers/dodecahedron20.yaml). The format, for plugin authors who
// define another marker:
//
//   name: dodecahedron20
//   radius_mm: 50                 # sphere through every LED (thesis §5.1: 50 mm)
//   emission_half_angle_deg: 60   # LED visible while the viewing angle to its normal is below it
//   led_radius_mm: 1.5            # optional: radius of the emitting area (spot size in images)
//   colours:                      # the colour set, with the default hue class of each colour
//     - {name: red, hue_min_deg: 340, hue_max_deg: 20}   # may wrap through 0
//   leds:                         # id, colour name, position on the sphere (marker frame),
//   neighbours
//     - {id: 1, colour: red, position_mm: [-17.84, 24.55, 39.73], neighbours: [2, 5, 8]}
//
// The LED normal (emission axis) is the radial direction. Loading validates the marker: ids unique,
// colours known, positions on the sphere, neighbours existing and symmetric, and every star (an LED
// and its neighbours' colours) unique, so that one complete star fixes the orientation (§4.3.1.6).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mimic/hue.hpp"  // the colour classes are hue intervals
#include "mimic/resource_kind.hpp"

namespace mimic {

struct MarkerLed {
  int id = 0;
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();  // marker frame, centre at the origin
  int colour = 0;                                         // index into MarkerModel::colours
  std::vector<int> neighbours;                            // LED ids
};

struct MarkerColour {
  std::string name;                             // red, green, blue, yellow, purple
  double hue_min_deg = 0.0, hue_max_deg = 0.0;  // default class interval (may wrap through 0)
};

struct MarkerModel {
  std::string name;
  double radius_mm = 50.0;
  double emission_half_angle_deg = 60.0;
  double led_radius_mm = 1.5;
  std::vector<MarkerColour> colours;
  std::vector<MarkerLed> leds;

  // Index into `leds` of the LED with this id, -1 when none.
  int index_of(int led_id) const;
  // Index into `colours` of the colour with this name, -1 when none.
  int colour_index(const std::string& name) const;
  // Unit emission axis of LED i in the marker frame (the radial direction).
  Eigen::Vector3d normal(size_t i) const { return leds[i].position_mm.normalized(); }
};
MIMIC_RESOURCE_KIND(MarkerModel, "marker_model");

// Throws std::runtime_error naming the file and the LED for every violation (stars not unique,
// neighbours not symmetric, a position off the sphere).
MarkerModel read_marker_model(const std::filesystem::path& file);

// The checks of read_marker_model on a model in memory; `where` prefixes every message.
void validate_marker_model(const MarkerModel& model, const std::string& where);

// Colour pairs TRUE:READ_AS by name ("yellow:red": a yellow LED whose red chip dominates reads as
// red, thesis Table 5.3) as pairs of indices into `model.colours`. Throws std::runtime_error
// starting with `where` for an entry that is not TRUE:READ_AS or names an unknown colour.
std::vector<std::pair<int, int>> confusable_colour_pairs(const MarkerModel& model,
                                                         const std::vector<std::string>& pairs,
                                                         const std::string& where);

// The resource kind `marker_model` (field `file`) loads a std::shared_ptr<const MarkerModel>; it is
// registered by core (builtin_resources.hpp).

}  // namespace mimic
