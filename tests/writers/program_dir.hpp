// A robot program as found on disk, for the tests that run the `mimic` command and read its
// output back with readers.hpp: every file of the language's extensions in `dir`; the main file
// is the one of `main_ext` that no other file calls.
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mimic/packets/robot_program.hpp"

namespace mimic::testing {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline RobotProgram read_program_dir(const std::filesystem::path& dir, const std::string& language,
                                     const std::vector<std::string>& exts,
                                     const std::string& main_ext) {
  namespace fs = std::filesystem;
  RobotProgram p;
  p.language = language;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (std::find(exts.begin(), exts.end(), ext) == exts.end()) continue;
    p.files.push_back({e.path().filename().string(), slurp(e.path())});
  }
  std::sort(p.files.begin(), p.files.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& f : p.files) {
    if (fs::path(f.name).extension() != main_ext) continue;
    const std::string stem = fs::path(f.name).stem().string();
    bool called = false;
    for (const auto& g : p.files) {
      if (g.name == f.name || fs::path(g.name).stem() == stem) continue;
      for (const std::string& pat :
           {"CALL JOB:" + stem + "\r", "CALL " + stem + " ;", "    " + stem + ";", stem + "( )\r"})
        called = called || g.content.find(pat) != std::string::npos;
    }
    if (!called) p.main_file = f.name;
  }
  return p;
}

}  // namespace mimic::testing
