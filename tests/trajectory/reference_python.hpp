// Runs a script with the reference Python (numpy/scipy from Debian, MIMIC_REFERENCE_PYTHON) and
// returns its standard output as numbers.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace mimic::testref {

inline std::vector<double> run_python(const std::string& script) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto file = dir / ("mimic_traj_ref_" + std::to_string(::getpid()) + "_" +
                           std::to_string(std::hash<std::string>{}(script)) + ".py");
  {
    std::ofstream out(file);
    out << script;
  }
  const std::string cmd = std::string(MIMIC_REFERENCE_PYTHON) + " " + file.string();
  FILE* p = popen(cmd.c_str(), "r");
  std::vector<double> values;
  if (!p) return values;
  std::string text;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, n);
  const int rc = pclose(p);
  std::filesystem::remove(file);
  EXPECT_EQ(rc, 0) << "reference script failed:\n" << script;
  std::istringstream in(text);
  double v;
  while (in >> v) values.push_back(v);
  return values;
}

inline std::string list(const std::vector<double>& v) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
  s << "]";
  return s.str();
}

}  // namespace mimic::testref
