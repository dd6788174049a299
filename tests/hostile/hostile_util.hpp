// Running `mimic` on hostile input: a private verdict cache, a time limit that turns a hang into
// a visible failure, and the checks every case shares.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/command.hpp"

namespace hostile {

inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// `mimic ARGS` with its own plugin-scan cache; killed after 900 s (exit 137 = a hang).
// $MIMIC_HOSTILE_WRAPPER runs it under a checker, e.g. "valgrind -q --error-exitcode=99
// --trace-children=yes" (a memory error then shows as exit 99).
inline mimic_test::CommandResult mimic(const std::string& args) {
  static const std::filesystem::path cache = mimic_test::temp_dir("hostile-cache");
  const char* wrapper = std::getenv("MIMIC_HOSTILE_WRAPPER");
  return mimic_test::run_command("env XDG_CACHE_HOME=" + quoted(cache.string()) +
                                 " timeout -s KILL 900 " + (wrapper ? wrapper : "") + " " +
                                 MIMIC_CLI + " " + args);
}

// The outcome of a refused case: no signal, exit 1 or 2, the file named.
inline void expect_refused(const mimic_test::CommandResult& r, const std::string& file_name,
                           const std::string& fragment = {}) {
  EXPECT_LT(r.exit_code, 128) << "ended by a signal or hung:\n" << r.output;
  EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << "exit " << r.exit_code << "\n" << r.output;
  EXPECT_NE(r.output.find(file_name), std::string::npos)
      << "the message does not name " << file_name << ":\n"
      << r.output;
  if (!fragment.empty()) {
    EXPECT_NE(r.output.find(fragment), std::string::npos) << "expected '" << fragment << "':\n"
                                                          << r.output;
  }
}

}  // namespace hostile
