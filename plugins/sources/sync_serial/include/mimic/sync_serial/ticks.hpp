// How far the synchronisation device has triggered: the `ticks` packets of the `sync_serial` stage,
// read by `sync_frames` to match the cameras' frames to the device's triggers.
#pragma once

#include <cstdint>
#include <mimic/packet.hpp>

namespace mimic::sync_serial {

struct SyncTicks {
  int64_t frames_triggered = 0;  // triggers since START: frames 0 .. frames_triggered-1 exist
  bool final = false;            // the device's own count at STOP
  double period_s = 0.04;
};

}  // namespace mimic::sync_serial

namespace mimic {
MIMIC_PACKET_TYPE(sync_serial::SyncTicks, "sync_ticks");
}
