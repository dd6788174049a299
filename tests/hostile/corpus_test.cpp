// Every file of the hostile corpus through the real `mimic` command: bad/ files are refused with
// a message naming the file (and the fragment of <file>.expect), good/ files are accepted.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "hostile/hostile_util.hpp"

namespace fs = std::filesystem;

namespace {

struct Case {
  std::string kind;  // poses, io, calibration, marker
  bool good = false;
  fs::path file;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file.string(); }

std::vector<Case> corpus() {
  std::vector<Case> cases;
  for (const auto& kind : {"poses", "io", "calibration", "marker"})
    for (const auto& verdict : {"bad", "good"}) {
      const fs::path dir = fs::path(MIMIC_HOSTILE_CORPUS) / kind / verdict;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() != ".expect")
          cases.push_back({kind, std::string(verdict) == "good", e.path()});
    }
  std::sort(cases.begin(), cases.end(),
            [](const Case& a, const Case& b) { return a.file < b.file; });
  return cases;
}

// The command that reads the file, in the shape the shipped pipelines document.
std::string command_for(const Case& c, const fs::path& out) {
  const std::string f = hostile::quoted(c.file.string());
  const std::string images = " --set 'source.paths=/nonexistent/*.png,/nonexistent/*.png'";
  if (c.kind == "poses")
    return "run program-from-trajectory.yaml --quiet --set source.path=" + f +
           " --set out.dir=" + hostile::quoted(out.string());
  if (c.kind == "io")
    return "run program-from-trajectory.yaml --quiet --set io.path=" + f +
           " --set out.dir=" + hostile::quoted(out.string());
  if (c.kind == "calibration")
    return "validate track-files.yaml --set rig.calibration=" + f + images;
  return "validate track-files.yaml --set marker.file=" + f + images;
}

class HostileCorpus : public ::testing::TestWithParam<Case> {};

TEST_P(HostileCorpus, NoSignalClearVerdict) {
  const Case& c = GetParam();
  const fs::path out = mimic_test::temp_dir("hostile-out") / c.file.filename();
  const auto r = hostile::mimic(command_for(c, out));
  if (c.good) {
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return;
  }
  const std::string expect = mimic_test::read_file(c.file.string() + ".expect");
  hostile::expect_refused(r, c.file.filename().string(), expect);
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string n = info.param.kind + "_" + (info.param.good ? "good_" : "bad_") +
                  info.param.file.filename().string();
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Files, HostileCorpus, ::testing::ValuesIn(corpus()), case_name);

}  // namespace
