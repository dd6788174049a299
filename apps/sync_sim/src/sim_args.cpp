#include "mimic/sync_sim/sim_args.hpp"

#include <cmath>
#include <cstdlib>

namespace mimic::sync_sim {

namespace {

double number(const std::string& s, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end) throw UsageError(what + " needs a number, got '" + s + "'");
  return v;
}

// "INPUT:EVERY_S:HOLD_S"
Press parse_press(const std::string& v, const std::string& flag) {
  Press p;
  const auto c1 = v.find(':'), c2 = v.rfind(':');
  if (c1 == std::string::npos || c2 == c1) throw UsageError("--press wants INPUT:EVERY_S:HOLD_S");
  p.input = static_cast<int>(number(v.substr(0, c1), flag));
  p.every_s = number(v.substr(c1 + 1, c2 - c1 - 1), flag);
  p.hold_s = number(v.substr(c2 + 1), flag);
  if (p.input < 0 || p.input > 3 || p.every_s <= 0 || p.hold_s <= 0 || p.hold_s >= p.every_s)
    throw UsageError("--press: input 0..3, 0 < HOLD_S < EVERY_S");
  return p;
}

}  // namespace

SimArgs parse_sim_args(const std::vector<std::string>& args) {
  SimArgs a;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& k = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(k + " needs a value");
      return args[++i];
    };
    if (k == "--link") {
      a.link = value();
    } else if (k == "--truth") {
      a.truth = value();
    } else if (k == "--firmware") {
      a.firmware = value();
    } else if (k == "--corrupt") {
      a.corrupt = number(value(), k);
      if (a.corrupt < 0 || a.corrupt > 1) throw UsageError("--corrupt is a probability 0..1");
    } else if (k == "--seed") {
      a.seed = static_cast<uint32_t>(number(value(), k));
    } else if (k == "--seconds") {
      a.seconds = number(value(), k);
    } else if (k == "--press") {
      a.presses.push_back(parse_press(value(), k));
    } else if (k == "--help" || k == "-h") {
      throw UsageError("the synchronisation firmware in simavr behind a pseudo-terminal");
    } else {
      throw UsageError("unknown argument '" + k + "'");
    }
  }
  return a;
}

bool press_held(const Press& p, double sim_s) {
  return std::fmod(sim_s, p.every_s) >= p.every_s - p.hold_s;
}

}  // namespace mimic::sync_sim
