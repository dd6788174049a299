// The parent's side of a plugin scan on plain data: what the child wrote and how it ended,
// turned into a verdict. The child itself is started and read in plugin_scan.cpp.
#pragma once

#include <string>

#include "mimic/plugin_probe.hpp"

namespace mimic {

// What came back through the pipe before it closed, the deadline passed, or the child flooded.
struct ScanReply {
  std::string text;
  bool timed_out = false;
  bool flooded = false;  // more than a report may hold: the child was cut off
};

// The verdict for plugin `name` from its reply and its waitpid(2) status: "ok\n<report>" with a
// readable report is ok; "refused\n<why>" refused; anything else (a hang, a signal, an exit
// before replying, an unreadable report) names what happened.
PluginScanVerdict scan_verdict(const std::string& name, const ScanReply& reply, int wait_status,
                               int timeout_s);

}  // namespace mimic
