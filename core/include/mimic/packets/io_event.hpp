// A change of a digital or analogue signal during the demonstration (spray trigger, turntable;
// thesis Fig. 4.16).
#pragma once

#include <string>

#include "mimic/packet.hpp"

namespace mimic {

struct IoEvent {
  double t_s = 0.0;
  std::string signal;  // "spray", "turntable", ...
  double value = 0.0;  // 0/1 for digital signals
};
MIMIC_PACKET_TYPE(IoEvent, "io_event");

}  // namespace mimic
