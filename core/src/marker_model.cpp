// Marker model file (thesis §4.3.1.1 and Table 4.3). See marker_model.hpp.
#include "mimic/marker_model.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "builtin_resources.hpp"
#include "text_limits.hpp"

namespace mimic {

int MarkerModel::index_of(int led_id) const {
  for (size_t i = 0; i < leds.size(); ++i)
    if (leds[i].id == led_id) return static_cast<int>(i);
  return -1;
}

int MarkerModel::colour_index(const std::string& n) const {
  for (size_t i = 0; i < colours.size(); ++i)
    if (colours[i].name == n) return static_cast<int>(i);
  return -1;
}

namespace {

[[noreturn]] void refuse(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

void check_sizes(const MarkerModel& m, const std::string& where) {
  if (!(m.radius_mm >= kMinMarkerRadiusMm && m.radius_mm <= kMaxMarkerRadiusMm)) {
    std::ostringstream s;
    s << "radius_mm is " << m.radius_mm << ", expected a marker radius in [" << kMinMarkerRadiusMm
      << ", " << kMaxMarkerRadiusMm << "] mm";
    refuse(where, s.str());
  }
  if (!(m.emission_half_angle_deg > 0.0 && m.emission_half_angle_deg <= 180.0))
    refuse(where, "emission_half_angle_deg must be in (0, 180]");
  if (!(m.led_radius_mm > 0.0) || !(m.led_radius_mm <= m.radius_mm))
    refuse(where, "led_radius_mm must be a positive number not above radius_mm");
  if (m.leds.size() > kMaxMarkerLeds)
    refuse(where,
           std::to_string(m.leds.size()) + " LEDs, more than " + std::to_string(kMaxMarkerLeds));
}

void check_colours(const MarkerModel& m, const std::string& where) {
  if (m.colours.empty()) refuse(where, "the colour set is empty");
  std::set<std::string> names;
  for (const auto& c : m.colours) {
    if (c.name.empty()) refuse(where, "a colour has no name");
    if (!names.insert(c.name).second) refuse(where, "colour " + c.name + " is listed twice");
    if (!std::isfinite(c.hue_min_deg) || !std::isfinite(c.hue_max_deg))
      refuse(where, "colour " + c.name + " has a non-finite hue interval");
  }
}

// LED index by id; refuses a marker without LEDs and an id listed twice.
std::map<int, size_t> leds_by_id(const MarkerModel& m, const std::string& where) {
  if (m.leds.empty()) refuse(where, "the marker has no LEDs");
  std::map<int, size_t> by_id;
  for (size_t i = 0; i < m.leds.size(); ++i)
    if (!by_id.emplace(m.leds[i].id, i).second)
      refuse(where, "LED " + std::to_string(m.leds[i].id) + " is listed twice");
  return by_id;
}

void check_led(const MarkerModel& m, const MarkerLed& led, const std::map<int, size_t>& by_id,
               const std::string& where) {
  const std::string who = "LED " + std::to_string(led.id);
  if (led.colour < 0 || led.colour >= static_cast<int>(m.colours.size()))
    refuse(where,
           who + " has colour index " + std::to_string(led.colour) + " outside the colour set");
  if (!led.position_mm.allFinite()) refuse(where, who + " has a non-finite position");
  // Positions on the sphere: sphere fitting recovers the centre (§4.3.1.5), so an LED off the
  // sphere would bias every position. Tolerance: 0.1 % of the radius, at least 0.01 mm.
  const double tol_mm = std::max(0.01, 1e-3 * m.radius_mm);
  const double r = led.position_mm.norm();
  if (std::abs(r - m.radius_mm) > tol_mm) {
    std::ostringstream s;
    s << who << " is " << r << " mm from the centre, not on the sphere of radius_mm " << m.radius_mm
      << " (tolerance " << tol_mm << " mm)";
    refuse(where, s.str());
  }
  std::set<int> seen;
  for (int n : led.neighbours) {
    if (n == led.id) refuse(where, who + " lists itself as a neighbour");
    if (!seen.insert(n).second)
      refuse(where, who + " lists neighbour " + std::to_string(n) + " twice");
    if (!by_id.count(n))
      refuse(where, who + " has neighbour " + std::to_string(n) + ", which is no LED");
  }
}

// Two LEDs closer than kMinLedSpacingMm are one blob in every image (§4.3.1.1).
void check_spacing(const MarkerModel& m, const std::string& where) {
  for (size_t i = 0; i < m.leds.size(); ++i)
    for (size_t j = i + 1; j < m.leds.size(); ++j) {
      const double d = (m.leds[i].position_mm - m.leds[j].position_mm).norm();
      if (d < kMinLedSpacingMm) {
        std::ostringstream s;
        s << "LEDs " << m.leds[i].id << " and " << m.leds[j].id << " are " << d
          << " mm apart, closer than " << kMinLedSpacingMm << " mm (they coincide)";
        refuse(where, s.str());
      }
    }
}

void check_neighbours_symmetric(const MarkerModel& m, const std::map<int, size_t>& by_id,
                                const std::string& where) {
  for (const auto& led : m.leds)
    for (int n : led.neighbours) {
      const auto& other = m.leds[by_id.at(n)].neighbours;
      if (std::find(other.begin(), other.end(), led.id) == other.end())
        refuse(where, "LED " + std::to_string(led.id) + " has neighbour " + std::to_string(n) +
                          ", but LED " + std::to_string(n) + " does not list " +
                          std::to_string(led.id) + " (neighbours must be symmetric)");
    }
}

// Stars (§4.3.1.6): an LED's colour with the multiset of its neighbours' colours. Two equal stars
// would make one observed Y match two orientations.
void check_stars_unique(const MarkerModel& m, const std::map<int, size_t>& by_id,
                        const std::string& where) {
  std::map<std::pair<int, std::vector<int>>, int> stars;
  for (const auto& led : m.leds) {
    std::vector<int> around;
    for (int n : led.neighbours) around.push_back(m.leds[by_id.at(n)].colour);
    std::sort(around.begin(), around.end());
    auto [it, fresh] = stars.emplace(std::make_pair(led.colour, around), led.id);
    if (!fresh) {
      std::string list;
      for (int c : around) list += (list.empty() ? "" : ", ") + m.colours[c].name;
      refuse(where, "LED " + std::to_string(led.id) + " has the same star as LED " +
                        std::to_string(it->second) + " (" + m.colours[led.colour].name +
                        " with neighbours " + list + "): every star must be unique");
    }
  }
}

}  // namespace

void validate_marker_model(const MarkerModel& m, const std::string& where) {
  check_sizes(m, where);
  check_colours(m, where);
  const std::map<int, size_t> by_id = leds_by_id(m, where);
  for (const auto& led : m.leds) check_led(m, led, by_id, where);
  check_spacing(m, where);
  check_neighbours_symmetric(m, by_id, where);
  check_stars_unique(m, by_id, where);
}

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what,
                       const YAML::Node* node = nullptr) {
  std::string where = "marker model " + file.string();
  if (node && node->Mark().line >= 0)
    where +=
        ":" + std::to_string(node->Mark().line + 1) + ":" + std::to_string(node->Mark().column + 1);
  throw std::runtime_error(where + ": " + what);
}

template <typename T>
T scalar(const std::filesystem::path& file, const YAML::Node& parent, const std::string& key,
         const std::string& who) {
  const YAML::Node n = parent[key];
  if (!n) fail(file, who + " has no '" + key + "'", &parent);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(file, who + ": '" + key + "' has the wrong type", &n);
  }
}

}  // namespace

MarkerModel read_marker_model(const std::filesystem::path& file) {
  // Size and nesting are checked before yaml-cpp's recursive parser sees the text.
  const std::string text = read_limited_text(file, "marker model");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(file, "is not valid YAML (" + e.msg + " at line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (!root.IsMap()) fail(file, "expected a mapping with radius_mm, colours and leds");
  MarkerModel m;
  m.name =
      root["name"] ? scalar<std::string>(file, root, "name", "the marker") : file.stem().string();
  m.radius_mm = scalar<double>(file, root, "radius_mm", "the marker");
  if (root["emission_half_angle_deg"])
    m.emission_half_angle_deg = scalar<double>(file, root, "emission_half_angle_deg", "the marker");
  if (root["led_radius_mm"])
    m.led_radius_mm = scalar<double>(file, root, "led_radius_mm", "the marker");
  const YAML::Node colours = root["colours"];
  if (!colours || !colours.IsSequence()) fail(file, "'colours' must be a list", &root);
  for (const auto& c : colours) {
    if (!c.IsMap()) fail(file, "a colour must be a map {name, hue_min_deg, hue_max_deg}", &c);
    MarkerColour mc;
    mc.name = scalar<std::string>(file, c, "name", "a colour");
    mc.hue_min_deg = scalar<double>(file, c, "hue_min_deg", "colour " + mc.name);
    mc.hue_max_deg = scalar<double>(file, c, "hue_max_deg", "colour " + mc.name);
    m.colours.push_back(mc);
  }
  const YAML::Node leds = root["leds"];
  if (!leds || !leds.IsSequence()) fail(file, "'leds' must be a list", &root);
  for (const auto& l : leds) {
    if (!l.IsMap()) fail(file, "an LED must be a map {id, colour, position_mm, neighbours}", &l);
    MarkerLed led;
    led.id = scalar<int>(file, l, "id", "an LED");
    const std::string who = "LED " + std::to_string(led.id);
    const std::string colour = scalar<std::string>(file, l, "colour", who);
    led.colour = m.colour_index(colour);
    if (led.colour < 0)
      fail(file, who + " has colour '" + colour + "', which is not in the colour set", &l);
    const YAML::Node p = l["position_mm"];
    if (!p || !p.IsSequence() || p.size() != 3)
      fail(file, who + ": position_mm must be a list of 3 numbers", &l);
    for (int k = 0; k < 3; ++k) {
      try {
        led.position_mm[k] = p[k].as<double>();
      } catch (const YAML::Exception&) {
        fail(file, who + ": position_mm must be a list of 3 numbers", &l);
      }
    }
    const YAML::Node nb = l["neighbours"];
    if (!nb || !nb.IsSequence()) fail(file, who + ": neighbours must be a list of LED ids", &l);
    for (const auto& n : nb) {
      try {
        led.neighbours.push_back(n.as<int>());
      } catch (const YAML::Exception&) {
        fail(file, who + ": neighbours must be a list of LED ids", &l);
      }
    }
    m.leds.push_back(led);
  }
  validate_marker_model(m, "marker model " + file.string());
  return m;
}

void register_marker_model_resource(Registrar& registrar) {
  ResourceFactory f;
  f.spec.kind(std::string(ResourceTraits<MarkerModel>::kind))
      .doc("luminous marker: LED positions, colours, neighbours and colour set (thesis §4.3.1.1)");
  f.spec.required("file", ParamType::path).doc("the marker YAML file (pipelines/markers/)");
  f.load = [](const Params& p) -> std::shared_ptr<const void> {
    return std::make_shared<const MarkerModel>(read_marker_model(p.string("file")));
  };
  registrar.add_resource(std::move(f));
}

std::vector<std::pair<int, int>> confusable_colour_pairs(const MarkerModel& model,
                                                         const std::vector<std::string>& pairs,
                                                         const std::string& where) {
  std::vector<std::pair<int, int>> out;
  for (const std::string& pair : pairs) {
    const auto colon = pair.find(':');
    if (colon == std::string::npos) {
      throw std::runtime_error(where + ": confusable entry '" + pair +
                               "' is not TRUE:READ_AS (e.g. yellow:red)");
    }
    const int truth = model.colour_index(pair.substr(0, colon));
    const int read_as = model.colour_index(pair.substr(colon + 1));
    if (truth < 0 || read_as < 0) {
      throw std::runtime_error(where + ": confusable entry '" + pair +
                               "' names a colour the marker '" + model.name + "' does not have");
    }
    out.emplace_back(truth, read_as);
  }
  return out;
}

}  // namespace mimic
