// Marker model: the shipped thesis marker and broken marker files, each with a
// message naming the LED.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "mimic/marker_model.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kMarker = fs::path(MIMIC_SOURCE_DIR) / "pipelines/markers/dodecahedron20.yaml";

std::string read_all(const fs::path& f) {
  std::ifstream in(f);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string error_for(const std::string& text, const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("mimic_sim_marker_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path f = dir / name;
  std::ofstream(f) << text;
  try {
    mimic::read_marker_model(f);
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
    return msg;
  }
  return "(no error)";
}

// Replaces the first match of `pattern` in `text`.
std::string edit(const std::string& text, const std::string& pattern, const std::string& with) {
  const std::string out =
      std::regex_replace(text, std::regex(pattern), with, std::regex_constants::format_first_only);
  EXPECT_NE(out, text) << "pattern " << pattern << " not found";
  return out;
}

}  // namespace

TEST(MarkerModel, ThesisMarkerLoads) {
  const auto m = mimic::read_marker_model(kMarker);
  EXPECT_EQ(m.leds.size(), 20u);
  EXPECT_DOUBLE_EQ(m.radius_mm, 50.0);
  ASSERT_EQ(m.colours.size(), 5u);
  const std::vector<std::string> names = {"red", "green", "blue", "yellow", "purple"};
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(m.colours[i].name, names[i]);
  // Closed form: a dodecahedron of circumradius R has edge a = 4 R / (sqrt(3) (1 + sqrt(5))), and
  // each vertex has exactly three others at distance a.
  const double edge = 4.0 * 50.0 / (std::sqrt(3.0) * (1.0 + std::sqrt(5.0)));
  for (size_t i = 0; i < m.leds.size(); ++i) {
    EXPECT_NEAR(m.leds[i].position_mm.norm(), 50.0, 1e-5);
    std::set<int> at_edge;
    for (size_t j = 0; j < m.leds.size(); ++j)
      if (i != j && std::abs((m.leds[i].position_mm - m.leds[j].position_mm).norm() - edge) < 1e-4)
        at_edge.insert(m.leds[j].id);
    EXPECT_EQ(at_edge, std::set<int>(m.leds[i].neighbours.begin(), m.leds[i].neighbours.end()))
        << "LED " << m.leds[i].id;
    // Table 4.3: every star has all colours but one, so no neighbour shares the centre's colour.
    for (int n : m.leds[i].neighbours) EXPECT_NE(m.leds[m.index_of(n)].colour, m.leds[i].colour);
  }
  // Table 4.3 row 7: LED 7 is green at (-1, -0.32492, 0.200811) * 50 / 1.0705.
  const auto& led7 = m.leds[m.index_of(7)];
  EXPECT_EQ(m.colours[led7.colour].name, "green");
  EXPECT_NEAR(led7.position_mm.x(), -1.0 * 50.0 / 1.070466, 1e-3);
  EXPECT_EQ(m.index_of(99), -1);
}

TEST(MarkerModel, BrokenFilesNameTheLed) {
  const std::string good = read_all(kMarker);
  ASSERT_EQ(error_for(good, "good.yaml"), "(no error)");
  // Swapping the colours of the neighbours LED 1 (red) and LED 2 (green) keeps the colouring
  // proper but duplicates stars.
  std::string swapped = edit(good, R"(\{id: 1, colour: red)", "{id: 1, colour: XX");
  swapped = edit(swapped, R"(\{id: 2, colour: green)", "{id: 2, colour: red");
  swapped = edit(swapped, R"(\{id: 1, colour: XX)", "{id: 1, colour: green");
  const std::string dup = error_for(swapped, "dup_star.yaml");
  EXPECT_NE(dup.find("has the same star as LED"), std::string::npos) << dup;
  EXPECT_TRUE(std::regex_search(dup, std::regex("LED [0-9]+ has the same star as LED [0-9]+")))
      << dup;

  const std::string asym =
      error_for(edit(good, R"(neighbours: \[2, 5, 8\])", "neighbours: [2, 5, 9]"), "asym.yaml");
  EXPECT_NE(asym.find("LED 1 has neighbour 9, but LED 9 does not list 1"), std::string::npos)
      << asym;

  const std::string off = error_for(
      edit(good, R"(\[-17.841104, 24.556174, 39.732724\])", "[-17.841104, 24.556174, 41.0]"),
      "off_sphere.yaml");
  EXPECT_NE(off.find("LED 1 is "), std::string::npos) << off;
  EXPECT_NE(off.find("not on the sphere"), std::string::npos) << off;

  const std::string colour =
      error_for(edit(good, R"(\{id: 4, colour: yellow)", "{id: 4, colour: cyan"), "colour.yaml");
  EXPECT_NE(colour.find("LED 4 has colour 'cyan'"), std::string::npos) << colour;

  const std::string missing = error_for(
      edit(good, R"(neighbours: \[13, 16, 19\])", "neighbours: [13, 16, 42]"), "missing.yaml");
  EXPECT_NE(missing.find("LED 20 has neighbour 42, which is no LED"), std::string::npos) << missing;

  const std::string twice = error_for(edit(good, R"(\{id: 20,)", "{id: 19,"), "twice.yaml");
  EXPECT_NE(twice.find("LED 19 is listed twice"), std::string::npos) << twice;

  const std::string self =
      error_for(edit(good, R"(neighbours: \[3, 5, 6\])", "neighbours: [3, 4, 6]"), "self.yaml");
  EXPECT_NE(self.find("LED 4 lists itself"), std::string::npos) << self;

  const std::string pos = error_for(
      edit(good, R"(position_mm: \[0.000000, -30.353100, 39.732724\])", "position_mm: [0, 1]"),
      "pos.yaml");
  EXPECT_NE(pos.find("LED 4: position_mm must be a list of 3 numbers"), std::string::npos) << pos;

  EXPECT_NE(error_for("radius_mm: [\n", "garbage.yaml").find("not valid YAML"), std::string::npos);
  EXPECT_NE(error_for(edit(good, R"(radius_mm: 50)", "radius_mm: -5"), "radius.yaml")
                .find("radius_mm is -5, expected a marker radius in [1, 1000] mm"),
            std::string::npos);
}
