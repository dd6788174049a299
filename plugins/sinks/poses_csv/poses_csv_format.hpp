// The pose CSV: header `frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px` (mm, s). status is `ok` or
// `lost: <reason>` (commas in the reason become semicolons so that every row has 12 fields);
// a lost row has nan position and orientation.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "mimic/packets/pose.hpp"

namespace mimic::poses_csv {

constexpr const char* kHeader = "frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px";

std::string format_row(const MarkerPose& p);

// Reads a pose CSV written by format_row (or any CSV with this header); throws
// std::runtime_error naming the file and line on a malformed row.
std::vector<MarkerPose> read_poses_csv(const std::string& path);

}  // namespace mimic::poses_csv
